"""The reference work's first case: a trimmed approach flown to the ground with the controls
fixed, with and without ground effect; step-size independence, determinism, the summary and
the command line.

Physics of the pair: near the ground the wing's image vortex cuts the downwash at the tail,
so the tail lifts more and the airplane pitches nose-down (Datcom 4.7.1; Katzoff & Sweberg,
NACA Report 738). With the elevator held at its free-air trim, the ground-effect run meets
the runway at a lower pitch attitude.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from terminal_sim_ros.cli import main
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.runner import RunResult, run_scenario
from terminal_sim_ros.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
PAIR = ('calm_no_flare', 'calm_no_flare_no_ground_effect')
MAINS = ('left', 'right')


@pytest.fixture(scope='module')
def runs() -> dict[tuple[str, float], RunResult]:
    """Both scenarios at the scenario step (5 ms) and at half of it."""
    out = {}
    for name in PAIR:
        scn = load_scenario(name)
        assert scn.run.dt_s == 0.005
        for dt in (0.005, 0.0025):
            out[(name, dt)] = run_scenario(scn, dt_s=dt)
    return out


def _first_contact_time(res: RunResult) -> tuple[float, list[str]]:
    """First history sample with a tire on the runway, and the legs in order of contact."""
    h = res.history
    first = {}
    for name in h.leg_names:
        on = np.nonzero(h.leg(name, L.YL_CONTACT) > 0.5)[0]
        if len(on):
            first[name] = float(h.time_s[on[0]])
    order = sorted(first, key=lambda n: first[n])
    return min(first.values()), order


@pytest.mark.parametrize('name', PAIR)
def test_both_runs_touch_down(runs: dict, name: str) -> None:
    """A touchdown event, consistent with the recorded tire contact (within a step)."""
    res = runs[(name, 0.005)]
    td = res.summary.to_dict()['touchdown']
    assert td is not None
    t_contact, order = _first_contact_time(res)
    # outputs are sampled at step starts, the event is located inside the step
    assert t_contact - 0.005 - 1e-9 <= td['time_s'] <= t_contact + 1e-9
    assert set(order) >= set(MAINS)
    assert td['order'][0] == order[0]
    assert td['sink_rate_mps'] > 0.0
    assert max(res.summary.to_dict()['gear'][m]['max_vertical_n'] for m in MAINS) > 1000.0


@pytest.mark.parametrize('name', PAIR)
def test_peak_main_gear_load_does_not_depend_on_the_step(runs: dict, name: str) -> None:
    """Halving the step changes the peak main-gear vertical load by less than 2 %.

    Measured: +0.07 % (ground effect) and +0.01 % (no ground effect).
    """
    peak = {dt: max(runs[(name, dt)].summary.to_dict()['gear'][m]['max_vertical_n'] for m in MAINS)
            for dt in (0.005, 0.0025)}
    assert peak[0.0025] == pytest.approx(peak[0.005], rel=0.02)
    t5 = runs[(name, 0.005)].summary.to_dict()['touchdown']['time_s']
    t25 = runs[(name, 0.0025)].summary.to_dict()['touchdown']['time_s']
    assert t25 == pytest.approx(t5, abs=0.005)


def test_ground_effect_lowers_the_pitch_at_touchdown(runs: dict) -> None:
    """Pitch at touchdown is lower with ground effect (measured -5.9 deg vs +3.1 deg)."""
    with_ge = runs[(PAIR[0], 0.005)].summary.to_dict()['touchdown']
    without = runs[(PAIR[1], 0.005)].summary.to_dict()['touchdown']
    assert with_ge['pitch_deg'] < without['pitch_deg'] - 1.0
    # without ground effect the trimmed approach meets the runway nose-up on the mains, at
    # about the trimmed -1 deg flight path; the pitch is the trim attitude
    assert without['order'][0] in MAINS
    assert without['flight_path_deg'] == pytest.approx(-1.0, abs=0.2)


def test_database_moment_is_nose_down_at_the_touchdown_height(runs: dict) -> None:
    """Cm at the touchdown alpha, flap, elevator and h/b is below its free-air value."""
    res = runs[(PAIR[0], 0.005)]
    h = res.history
    t_td = res.summary.to_dict()['touchdown']['time_s']
    alpha = float(np.interp(t_td, h.time_s, h.y[:, L.Y_ALPHA_RAD]))
    hb = float(np.interp(t_td, h.time_s, h.y[:, L.Y_HB]))
    flap = float(np.interp(t_td, h.time_s, h.act[:, L.A_FLAP_RAD]))
    elevator = float(np.interp(t_td, h.time_s, h.act[:, L.A_ELEVATOR_RAD]))
    assert flap == pytest.approx(math.radians(30.0), abs=1e-9)
    assert 0.0 < hb < 0.3
    db = res.scenario.aircraft.aero
    near = db.evaluate(alpha_rad=alpha, flap_rad=flap, elevator_rad=elevator, hb=hb)['Cm']
    free = db.evaluate(alpha_rad=alpha, flap_rad=flap, elevator_rad=elevator)['Cm']
    assert near < free - 0.01


@pytest.mark.parametrize('name', PAIR)
def test_same_run_twice_is_bit_identical(runs: dict, name: str) -> None:
    """Determinism: every recorded number, the events and the summary repeat exactly."""
    a = runs[(name, 0.005)]
    b = run_scenario(load_scenario(name))
    for field in ('time_s', 'x', 'act', 'y', 'env', 'peaks'):
        assert np.array_equal(getattr(a.history, field), getattr(b.history, field)), field
    assert a.history.events == b.history.events
    sa = {k: v for k, v in a.summary.to_dict().items() if k != 'wall_s'}
    sb = {k: v for k, v in b.summary.to_dict().items() if k != 'wall_s'}
    assert sa == sb


# --- the summary and the command line ------------------------------------------------------

TOUCHDOWN_KEYS = {'time_s', 'order', 'sink_rate_mps', 'pitch_deg', 'roll_deg',
                  'flight_path_deg', 'airspeed_mps'}
GEAR_KEYS = {'max_vertical_n', 'max_lateral_n', 'max_stroke_m'}
CLEARANCE_KEYS = {'left_wingtip', 'right_wingtip', 'tail', 'propeller'}
TOP_KEYS = {'touchdown', 'gear', 'clearance_min_m', 'strikes', 'bounces', 'stopped',
            'rollout_distance_m', 'max_lateral_deviation_m', 'sim_time_s', 'steps', 'wall_s'}


def test_cli_sim_json_has_every_summary_field(runs: dict,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """``terminal-sim sim calm_no_flare --json`` prints one parseable JSON object."""
    assert main(['sim', 'calm_no_flare', '--json']) == 0
    captured = capsys.readouterr()
    assert captured.err == ''
    s = json.loads(captured.out)
    assert TOP_KEYS <= set(s)
    assert TOUCHDOWN_KEYS <= set(s['touchdown'])
    assert set(s['gear']) == {'nose', 'left', 'right'}
    for leg in s['gear'].values():
        assert GEAR_KEYS <= set(leg)
        assert all(isinstance(leg[k], float) and math.isfinite(leg[k]) for k in GEAR_KEYS)
    assert CLEARANCE_KEYS <= set(s['clearance_min_m'])
    assert isinstance(s['strikes'], list) and isinstance(s['bounces'], int)
    assert isinstance(s['stopped'], bool)
    assert s['steps'] == 12000 and s['sim_time_s'] == pytest.approx(60.0)
    assert s['wall_s'] > 0.0
    # the same numbers as the library call (the JSON is the summary)
    ref = runs[('calm_no_flare', 0.005)].summary.to_dict()
    assert s['touchdown']['time_s'] == ref['touchdown']['time_s']
    assert s['gear'] == ref['gear']
    # the structure-point clearances are heights above the runway over the run: the lowest
    # point of each is below its height in the trimmed approach
    h = runs[('calm_no_flare', 0.005)].history
    for name in CLEARANCE_KEYS:
        assert s['clearance_min_m'][name] <= h.point(name, L.YP_CLEARANCE_M)[0]
        assert s['clearance_min_m'][name] == pytest.approx(
            float(np.min(h.point(name, L.YP_CLEARANCE_M))), abs=0.05)


def _exit_code(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as stop:        # argparse errors leave through SystemExit
        return int(stop.code)


def _scenario_text() -> str:
    return (ROOT / 'config' / 'scenarios' / 'calm_no_flare.yaml').read_text(encoding='utf-8')


@pytest.mark.parametrize(('argv', 'needle'), [
    (['sim', 'calm_no_flare', '--dt-s=-0.005'], '--dt-s'),
    (['sim', 'calm_no_flare', '--dt-s', 'nan'], '--dt-s'),
    (['sim', 'no_such_scenario_anywhere'], 'no_such_scenario_anywhere'),
    (['trim', '--aircraft', 'navion'], 'required'),
    (['trim', '--aircraft', 'navion', '--airspeed-mps', '32', '--gamma-deg', '-1'],
     '--altitude-m'),
    (['fly'], 'fly'),
])
def test_cli_bad_arguments_exit_2_with_one_line(argv: list[str], needle: str,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """Bad arguments: exit code 2, exactly one line on stderr, nothing on stdout."""
    assert _exit_code(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ''
    assert captured.err.endswith('\n') and captured.err.count('\n') == 1
    assert needle in captured.err


@pytest.mark.parametrize(('old', 'new', 'key'), [
    ('height_m: 30.0', 'height_m: .nan', 'initial.height_m'),
    ('schema_version: 1', 'schema_version: 1\ncolour: red', 'colour'),
    ('  flap_deg: 30.0', '  flap_deg: 30.0\n  flaps_deg: 30.0', 'initial.flaps_deg'),
])
def test_cli_bad_scenario_file_exits_2_naming_file_and_key(
        tmp_path: Path, old: str, new: str, key: str,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A scenario with a NaN or an unknown key: one line naming the file and the key."""
    text = _scenario_text()
    assert old in text
    path = tmp_path / 'bad_scenario.yaml'
    path.write_text(text.replace(old, new, 1), encoding='utf-8')
    assert _exit_code(['sim', str(path), '--json']) == 2
    captured = capsys.readouterr()
    assert captured.out == ''
    assert captured.err.count('\n') == 1
    assert str(path) in captured.err and key in captured.err


def test_crosswind_rollout_loads_at_200_hz_are_those_of_1000_hz() -> None:
    """The tire relaxation sets the sub-steps while rolling (|v| / sigma up to 1 per
    sub-step): every leg's peak vertical, lateral and longitudinal load of the crosswind
    landing at 200 Hz is within 1 % of the 1000 Hz run, the rollout within 0.5 m.

    Measured: nose lateral -0.66 % (489.9 N against 493.1 N), every other peak within
    0.1 %, rollout 266.60 m against 266.65 m.
    """
    from terminal_sim_ros.runner import run_summary
    from terminal_sim_ros.scenario import load_scenario
    scn = load_scenario('crosswind_8mps')
    coarse = run_summary(scn).to_dict()
    fine = run_summary(scn, dt_s=0.001).to_dict()
    for leg, peaks in fine['gear'].items():
        for key in ('max_vertical_n', 'max_lateral_n', 'max_longitudinal_n'):
            assert coarse['gear'][leg][key] == pytest.approx(peaks[key], rel=0.01), (leg, key)
    assert coarse['rollout_distance_m'] == pytest.approx(fine['rollout_distance_m'], abs=0.5)

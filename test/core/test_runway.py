"""Runway excursions: veer-off, overrun and undershoot are seen; a normal landing has none.

The runway's size does not enter the dynamics, so a copy of a scenario on a narrower or
shorter runway flies the same trajectory: the tests narrow or shorten the runway against
the wheel track that the normal landing recorded, and shift the start of a fixed-controls
approach back so that its wheels meet the ground before the threshold.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.metrics import main_legs, runway_metrics
from terminal_sim_ros.runner import run_scenario, run_summary
from terminal_sim_ros.scenario import FlightStart, Scenario, load_scenario
from terminal_sim_ros.session.session import RunResult
from terminal_sim_ros.session.summary import RunSummary, RunwayMetrics
from terminal_sim_ros.study.grid import summary_row


@pytest.fixture(scope='module')
def landing() -> RunResult:
    return run_scenario(load_scenario('crosswind_8mps'))


def _on_runway(scn: Scenario, **size: float) -> Scenario:
    return replace(scn, runway=replace(scn.runway, **size))


def _track(result: RunResult) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per main leg, the contact point (x, y) at the samples where the leg is on the ground."""
    h = result.history
    out = {}
    for name in main_legs(h.leg_names):
        on = h.leg(name, L.YL_CONTACT) > 0.5
        out[name] = (h.leg(name, L.YL_POINT_RWY_M)[on], h.leg(name, L.YL_POINT_RWY_M + 1)[on])
    return out


def _without_runway(s: RunSummary) -> dict[str, object]:
    return {k: v for k, v in s.to_dict().items() if k not in ('runway', 'wall_s')}


def test_a_normal_landing_stays_on_the_runway(landing: RunResult) -> None:
    s = landing.summary
    rw = s.runway
    assert rw is not None and s.touchdown is not None and s.stopped
    assert rw.excursion is None and rw.excursion_time_s is None
    half_m = 0.5 * landing.scenario.runway.width_m
    widest = max(float(np.max(np.abs(y))) for _, y in _track(landing).values())
    assert rw.min_edge_margin_m == pytest.approx(half_m - widest, abs=1e-12)
    assert 0.0 < rw.min_edge_margin_m < half_m
    assert s.rollout_distance_m is not None and rw.stop_distance_m is not None
    assert rw.stop_distance_m == pytest.approx(s.touchdown.x_m + s.rollout_distance_m,
                                               rel=1e-12)
    # the first leg's contact point at the touchdown: near the CG, past the threshold
    assert rw.touchdown_distance_m is not None and rw.touchdown_distance_m > 0.0
    assert abs(rw.touchdown_distance_m - s.touchdown.x_m) < 3.0
    assert rw.stop_distance_m < landing.scenario.runway.length_m


def test_a_wheel_beyond_the_paved_width_is_a_veer_off(landing: RunResult) -> None:
    """On a runway 1 m narrower than the recorded wheel track, the summary-only run (the
    sweep's) reports a veer-off to the side of the widest wheel, with the same flight."""
    track = _track(landing)
    name, (_, y) = max(track.items(), key=lambda kv: float(np.max(np.abs(kv[1][1]))))
    k = int(np.argmax(np.abs(y)))
    width_m = 2.0 * abs(float(y[k])) - 1.0
    narrow = run_summary(_on_runway(landing.scenario, width_m=width_m))
    assert _without_runway(narrow) == _without_runway(landing.summary)
    rw = narrow.runway
    assert rw is not None
    assert rw.excursion == ('veer_off_left' if y[k] < 0.0 else 'veer_off_right')
    assert rw.min_edge_margin_m == pytest.approx(-0.5, abs=1e-9)
    td = landing.summary.touchdown
    assert td is not None and rw.excursion_time_s is not None
    assert td.time_s <= rw.excursion_time_s <= float(landing.history.time_s[-1])
    # at the excursion time the wheel is at the edge (linear crossing between samples)
    h = landing.history
    y_at = np.interp(rw.excursion_time_s, h.time_s, h.leg(name, L.YL_POINT_RWY_M + 1))
    assert abs(y_at) == pytest.approx(0.5 * width_m, abs=0.05)
    # the sweep's row carries it
    row = summary_row({'case_id': 'c', 'approach_speed_mps': 33.0, 'crosswind_mps': 8.0},
                      narrow)
    assert row['runway_excursion'] == rw.excursion
    assert row['min_edge_margin_m'] == rw.min_edge_margin_m
    assert row['touchdown_distance_m'] == rw.touchdown_distance_m
    assert row['stop_distance_m'] == rw.stop_distance_m
    assert summary_row(row, landing.summary)['runway_excursion'] == ''


def test_a_wheel_past_the_far_end_is_an_overrun(landing: RunResult) -> None:
    rw0 = landing.summary.runway
    assert rw0 is not None and rw0.stop_distance_m is not None
    length_m = rw0.stop_distance_m - 50.0
    short = run_scenario(_on_runway(landing.scenario, length_m=length_m))
    assert _without_runway(short.summary) == _without_runway(landing.summary)
    rw = short.summary.runway
    assert rw is not None and rw.excursion == 'overrun'
    assert rw.min_edge_margin_m == rw0.min_edge_margin_m      # the width did not change
    h = short.history
    x_cg = np.interp(rw.excursion_time_s, h.time_s, h.x[:, 0])
    assert short.summary.stop_time_s is not None and rw.excursion_time_s is not None
    assert rw.excursion_time_s < short.summary.stop_time_s
    # a main wheel crosses the end a little behind the CG
    assert length_m < x_cg < length_m + 5.0
    xs = [x for x, _ in _track(short).values()]
    assert max(float(np.max(x)) for x in xs) > length_m


def test_a_first_contact_before_the_threshold_is_an_undershoot() -> None:
    """The fixed-controls approach started 400 m further back touches down 400 m earlier,
    before the threshold."""
    base = load_scenario('calm_no_flare')
    assert isinstance(base.start, FlightStart)
    early = replace(base, start=replace(base.start, x_m=base.start.x_m - 400.0))
    ref = run_summary(base)
    s = run_summary(early)
    assert s.touchdown is not None and ref.touchdown is not None
    assert ref.runway is not None and ref.runway.excursion is None
    rw = s.runway
    assert rw is not None and rw.excursion == 'undershoot'
    assert rw.excursion_time_s == s.touchdown.time_s
    assert rw.touchdown_distance_m is not None and ref.runway.touchdown_distance_m is not None
    assert rw.touchdown_distance_m == pytest.approx(ref.runway.touchdown_distance_m - 400.0,
                                                    abs=1e-6)
    assert rw.touchdown_distance_m < 0.0


def test_runway_metrics_of_a_history_that_never_touched(landing: RunResult) -> None:
    """Before the touchdown nothing is on the ground: no distances, no margin."""
    h = landing.history
    td = landing.summary.touchdown
    assert td is not None
    k = int(np.searchsorted(h.time_s, td.time_s)) - 1
    air = replace(h, time_s=h.time_s[:k], x=h.x[:k], y=h.y[:k],
                  events=tuple(e for e in h.events if e.time_s < h.time_s[k - 1]))
    assert runway_metrics(air, 1500.0, 30.0) == {
        'excursion': None, 'excursion_time_s': None, 'touchdown_distance_m': None,
        'stop_distance_m': None, 'min_edge_margin_m': None}


def test_the_runway_object_round_trips_and_rejects_an_unknown_kind(landing: RunResult
                                                                    ) -> None:
    d = landing.summary.to_dict()
    assert list(d).index('runway') == list(d).index('max_lateral_deviation_m') + 1
    assert RunSummary.from_dict(d).to_dict() == d
    bad = {**d['runway'], 'excursion': 'sideways'}
    with pytest.raises(ValueError, match='sideways'):
        RunwayMetrics.from_dict(bad)

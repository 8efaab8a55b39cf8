"""The shipped lattice database of the Navion (config/aircraft/navion_vlm_aero.yaml).

- It is the tool's output for the shipped geometry (the geometry's hash is in its
  provenance), in the core's format, with the kinds of terms of the classic database.
- Free air, at the Nelson reference condition (CL 0.41, Mach 0.158): derivatives against the
  published set (Nelson, *Flight Stability and Automatic Control*, 2nd ed., Navion
  data), with the bounds the comparison table of docs/aero_tool.md explains.
- Ground effect as a function of h/b (alpha 4 deg, flaps 0 and 30): more lift, less drag,
  a nose-down pitching moment, more up-elevator to trim, more roll damping and dihedral
  effect, less downwash lag; each monotonic toward the ground and small at one span.
- Stall: CLmax as the geometry's classic estimate, reached at a lower alpha near the ground.
- The core's landing scenarios run on it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math

import numpy as np
import pytest

from terminal_sim_ros.aerodb import corrections as C
from terminal_sim_ros.aerodb.geometry import load_geometry
from terminal_sim_ros.aerodb.report import DatabaseView, derivatives, trim
from terminal_sim_ros.core.aero import load_aero_database

from aerodb_helpers import NAVION_GEOMETRY, NAVION_VLM, ROOT

DEG = math.pi / 180.0
HB = np.array([0.07, 0.085, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.75, 1.0])


@pytest.fixture(scope='module')
def db():
    return load_aero_database(NAVION_VLM)


@pytest.fixture(scope='module')
def view(db) -> DatabaseView:
    return DatabaseView(db)


@pytest.fixture(scope='module')
def reference(view: DatabaseView) -> dict[str, float]:
    """Derivatives (stability axes) at the trimmed Nelson condition."""
    t = trim(view, 0.41, mach=0.158)
    d = derivatives(view, alpha_rad=t.alpha_rad, elevator_rad=t.elevator_rad, mach=0.158)
    d['static_margin'] = -d['Cm_alpha'] / d['CL_alpha']
    return d


def test_the_database_is_the_tools_output_for_the_shipped_geometry(db) -> None:
    digest = hashlib.sha256(NAVION_GEOMETRY.read_bytes()).hexdigest()[:16]
    assert digest in db.provenance['inputs'], 'regenerate: terminal-sim aero build navion'
    for key in ('method', 'inputs', 'generated_by', 'date', 'build', 'sources'):
        assert db.provenance.get(key), key
    assert NAVION_VLM.read_text(encoding='utf-8').startswith('# GENERATED')


def test_the_terms_are_those_of_the_classic_database(db) -> None:
    classic = load_aero_database(ROOT / 'config' / 'aircraft' / 'navion_classic_aero.yaml')
    ours = {t.name: t for t in db.terms}
    for t in classic.terms:
        assert t.name in ours, t.name
        assert ours[t.name].coefficient == t.coefficient
        assert ours[t.name].multiplier == t.multiplier, t.name
    assert db.has_axis('hb') and db.has_axis('mach') and db.has_axis('flap_rad')
    # ground effect on the stability and control derivatives, not only on CL, CD, Cm
    for name in ('Cl_p', 'Cn_beta', 'Cm_q', 'Cm_de', 'Cl_da', 'Cn_dr', 'Cm_alphadot'):
        assert 'hb' in ours[name].table.axes, name
    ref = db.reference
    assert ref.ground_effect_reference_m == pytest.approx((0.078, 0.0, 0.503), abs=2e-3)


# published (Nelson) value, and the largest relative difference accepted (explained in
# docs/aero_tool.md): the lattice misses the fuselage's end-plate and sidewash on the fin,
# the low-wing dihedral loss, and is inviscid (lift slopes 10-15 % above the flight data)
NELSON = {
    'CL_alpha': (4.44, 0.20), 'static_margin': (0.154, 0.25), 'Cm_alphadot': (-4.36, 0.35),
    'Cm_q': (-9.96, 0.45), 'CL_de': (0.355, 0.45), 'Cm_de': (-0.923, 0.45),
    'CY_beta': (-0.564, 0.45), 'Cl_beta': (-0.074, 0.55), 'Cn_beta': (0.071, 0.45),
    'Cl_p': (-0.410, 0.15), 'Cn_p': (-0.0575, 0.6), 'Cl_r': (0.107, 0.2),
    'Cn_r': (-0.125, 0.2), 'Cl_da': (-0.134, 0.25), 'CY_dr': (0.157, 0.35),
    'Cl_dr': (0.0107, 0.4), 'Cn_dr': (-0.072, 0.2),
}


@pytest.mark.parametrize('name', sorted(NELSON))
def test_free_air_derivatives_against_nelson(reference: dict[str, float], name: str) -> None:
    published, rel = NELSON[name]
    ours = reference[name]
    assert np.sign(ours) == np.sign(published), f'{name} {ours:+.4f} vs {published:+.4f}'
    assert ours == pytest.approx(published, rel=rel), f'{name} {ours:+.4f} vs {published:+.4f}'


def test_damping_in_pitch_against_datcom(reference: dict[str, float]) -> None:
    """CL_q and Cm_q against the Navion Datcom deck (7.7 and -14.9);
    Nelson's CL_q = 3.8 leaves out the tail's share."""
    assert reference['CL_q'] == pytest.approx(7.7, rel=0.3)
    assert reference['Cm_q'] == pytest.approx(-14.9, rel=0.15)


def test_adverse_aileron_yaw(reference: dict[str, float]) -> None:
    """Positive aileron (right trailing edge down, roll left) yaws right: adverse yaw."""
    assert reference['Cl_da'] < 0.0 < reference['Cn_da']


def _series(view: DatabaseView, flap: float) -> dict[str, np.ndarray]:
    out: dict[str, list[float]] = {}
    cl_trim = 0.6 if flap == 0.0 else 1.2
    for hb in np.append(HB, view.hb_free):
        kw = dict(alpha_rad=4.0 * DEG, flap_rad=flap, hb=float(hb), mach=0.1)
        c = view.coefficients(**kw)
        d = derivatives(view, **kw)
        t = trim(view, cl_trim, flap_rad=flap, hb=float(hb), mach=0.1)
        for k, v in list(c.items()) + list(d.items()) + [('elevator_trim', t.elevator_rad)]:
            out.setdefault(k, []).append(float(v))
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture(scope='module', params=[0.0, 30.0 * DEG], ids=['flap0', 'flap30'])
def series(request: pytest.FixtureRequest, view: DatabaseView) -> dict[str, np.ndarray]:
    return _series(view, request.param)


# quantity -> +1 if it grows toward the ground (as h/b falls), -1 if it falls
TRENDS = {'CL': 1, 'CD': -1, 'Cm': -1, 'elevator_trim': -1, 'Cl_p': -1, 'Cl_beta': -1,
          'Cn_p': -1, 'Cl_r': 1, 'CL_alphadot': -1, 'Cm_q': -1, 'Cm_alpha': -1}


@pytest.mark.parametrize('name', sorted(TRENDS))
def test_ground_effect_sign_and_trend(series: dict[str, np.ndarray], name: str) -> None:
    """Monotonic in h/b (up to 0.1 % of the free-air value) with the physical sign, and a
    real change at the lowest height."""
    v = series[name][:-1]               # h/b ascending, free air excluded
    free = series[name][-1]
    sign = TRENDS[name]
    steps = -np.diff(v) * sign          # change toward the ground, must be >= 0
    assert np.all(steps > -1e-3 * max(abs(free), 1e-3)), f'{name}: {v}'
    assert sign * (v[0] - free) > 0.02 * abs(free) or name == 'CD' and v[0] < free


def test_ground_effect_magnitudes(series: dict[str, np.ndarray]) -> None:
    """Lift +11 to +19 % and drag down near the ground (h/b 0.07); at one span lift and
    drag change by less than 1 %, the pitching moment by less than 0.004 and the
    derivatives by less than 2 % (measured: at most 1.6 %, CL_alphadot)."""
    i1 = int(np.argmin(np.abs(HB - 1.0)))
    assert 0.08 < series['CL'][0] / series['CL'][-1] - 1.0 < 0.25
    for k in ('CL', 'CD'):
        assert abs(series[k][i1] / series[k][-1] - 1.0) < 0.01, k
    assert abs(series['Cm'][i1] - series['Cm'][-1]) < 0.004
    for k in ('Cl_p', 'Cl_beta', 'Cn_beta', 'CY_beta', 'Cn_p', 'Cl_r', 'Cn_r', 'Cm_q',
              'CL_alphadot', 'Cm_de', 'Cl_da', 'Cn_dr'):
        assert abs(series[k][i1] / series[k][-1] - 1.0) < 0.02, k


def test_stall(view: DatabaseView) -> None:
    """CLmax of the database equals the classic estimate (Datcom 4.1.3.4, 6.1.4.3) in free
    air and near the ground (Datcom 4.7.1 shifts the lift curve), reached at a lower alpha
    near the ground."""
    geom = load_geometry(NAVION_GEOMETRY)
    a = np.linspace(0.0, 25.0, 501) * DEG
    for flap in (0.0, 30.0 * DEG):
        free = view.coefficients(alpha_rad=a, flap_rad=flap, mach=0.1)['CL']
        low = view.coefficients(alpha_rad=a, flap_rad=flap, hb=0.1, mach=0.1)['CL']
        assert free.max() == pytest.approx(C.cl_max(geom, flap), rel=0.03)
        assert low.max() == pytest.approx(free.max(), rel=0.05)
        assert a[np.argmax(low)] < a[np.argmax(free)] - 0.5 * DEG


def test_core_landing_scenarios_run_on_it(db) -> None:
    """The reference work's pair (trimmed approach, controls fixed, with and without ground
    effect) touches down; with ground effect the nose-down increment lowers the pitch
    attitude at touchdown (as with the classic database)."""
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    pitch = {}
    for name in ('calm_no_flare', 'calm_no_flare_no_ground_effect'):
        scn = load_scenario(name)
        scn = dataclasses.replace(scn, aircraft=scn.aircraft.with_aero(db))
        res = run_scenario(scn)
        td = res.summary.to_dict()['touchdown']
        assert td is not None, name
        assert max(res.summary.gear[m].max_vertical_n for m in ('left', 'right')) > 1e3
        pitch[name] = td['pitch_deg']
    assert pitch['calm_no_flare'] < pitch['calm_no_flare_no_ground_effect'] - 1.0


def test_reversed_flow_continues_the_flat_plate_to_180_deg(db) -> None:
    """Beyond +-90 deg of angle of attack (a gust from behind a parked airplane) the static
    tables go on to +-180 deg: continuous at +-90 deg, no lift and no pitching moment in a
    wind straight from behind, where the drag is the zero-alpha drag, and the broadside
    moment shrinking with the normal force (|sin alpha|) in between."""
    kw = dict(flap_rad=30.0 * DEG, hb=0.15, mach=0.1)
    at = {a: db.evaluate(alpha_rad=a * DEG, **kw) for a in (-180.0, -163.0, -90.0, -89.9, 0.0,
                                                             89.9, 90.0, 180.0)}
    assert db.terms[0].table.breakpoints[0][0] == pytest.approx(-np.pi)
    for a in (-180.0, 180.0):
        assert at[a]['CL'] == pytest.approx(0.0, abs=1e-9)   # the file's 12 digits
        assert at[a]['Cm'] == pytest.approx(0.0, abs=1e-9)
        assert at[a]['CD'] == pytest.approx(at[0.0]['CD'], rel=1e-9)
    for a, b in ((-90.0, -89.9), (90.0, 89.9)):
        assert at[a]['Cm'] == pytest.approx(at[b]['Cm'], abs=0.02)
    assert 0.0 < at[-163.0]['Cm'] < 0.5 * at[-90.0]['Cm']
    assert at[-163.0]['CL'] > 0.0          # normal force down: the flow comes from above

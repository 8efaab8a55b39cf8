"""NASA NESC check cases 2, 3 and 4, and analytic rigid-body checks, through the core.

NASA/TM-2015-218675 (NESC-RP-12-00770) check cases, flown through the compiled model and the
fixed-step RK4 integrator of :class:`~terminal_sim_ros.core.simulation.Simulation`:

- case 2, tumbling brick without damping (torque-free asymmetric body);
- case 3, tumbling brick with rate damping Clp = Cmq = Cnr = -1 (``brick_aero.dml``);
- case 4, sphere with drag (CD = 0.1) dropped over a non-rotating round Earth, 1/r^2 gravity.

Each signal is compared with SIM 05 (the ensemble reference of the report), linearly
interpolated to our time points (dt = 0.01 s, SIM 05's own step; its time column is restored
from single precision, see ``_csv``), and must lie within the spread of the reference tools:
the larger of max |SIM 04 - SIM 05| and max |SIM 06 - SIM 05| over the run
(``consensus_spread.txt``; computed here the same way for Mach and dynamic pressure, which that
file omits). Cases 2-3 are flown over a rotating WGS-84 Earth: the reference attitude is
converted to the initial, inertial NED frame, the air mass turns with the Earth, and the
translation, which the flat-Earth core cannot hold that tight, is checked after removing the
Coriolis term the core leaves out (the comment above the brick tests gives the physics).

The vehicle and aero files are ``test/data/nesc_*.yaml``. The reference data (the SIM 04-06
columns these tests read, and the spread file) are in ``test/data/nesc/``, whose README names
their source; a missing file fails the test that reads it.

The analytic checks (free fall in vacuum, torque-free asymmetric body) need no reference data.

Run ``python test/core/test_nesc.py --write-data`` to regenerate the two generated aero files;
``test_generated_aero_tables_match_their_generator`` fails when they are stale.
"""

from __future__ import annotations

import csv
import functools
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
import yaml

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core import units as U
from terminal_sim_ros.core.aircraft import Aircraft, ModelOptions, load_aircraft
from terminal_sim_ros.core.atmosphere import atmosphere
from terminal_sim_ros.core.simulation import Simulation, WindSample

Arr = npt.NDArray[np.float64]

CASE_DIRS = {2: 'Atmos_02_TumblingBrickNoDamping', 3: 'Atmos_03_TumblingBrickDamping',
             4: 'Atmos_04_DroppedSphereRoundNonRotation'}
DATA_DIR = Path(__file__).resolve().parent.parent / 'data'
NESC_DIR = DATA_DIR / 'nesc'
BRICK = DATA_DIR / 'nesc_brick.yaml'                      # damping aero (case 3)
BRICK_NO_DAMPING_AERO = DATA_DIR / 'nesc_brick_no_damping_aero.yaml'   # case 2
BRICK_AERO = DATA_DIR / 'nesc_brick_aero.yaml'            # generated
SPHERE = DATA_DIR / 'nesc_sphere.yaml'
SPHERE_AERO = DATA_DIR / 'nesc_sphere_aero.yaml'          # generated

# Vol II Table 73 (CASES.md); English units as the report gives them
MU_FT3PS2 = 1.407644175720511e16
RE_WGS84_FT = 20925646.32546
OMEGA_EARTH_RADPS = 7.292115e-5
J2 = 0.00108262982
R_SPHERE_FT = 20902254.5305

H0_FT = 30000.0                      # every case starts at 30000 ft (the CSVs; CASES.md 4)
RATES0_DEGPS = (10.0, 20.0, 30.0)    # inertial body rates at t = 0
T_END_S = 30.0
DT_S = 0.01                          # the SIM 05 output step
# a regularising speed far below any airspeed of the run after the first instant; at t = 0
# the airspeed is exactly zero, the rate terms are then large but multiply qbar = 0
V_REG_MPS = 1e-6

# --------------------------------------------------------------------------------------------
# Generated aero tables
# --------------------------------------------------------------------------------------------
# The core evaluates CL, CD and CY in stability axes (drag along the projection of the
# air-relative velocity on the body x-z plane, side force along body y). The sphere's drag
# acts along the relative wind: F = -qbar S CD (cos a cos b, sin b, sin a cos b); in
# stability axes this is CD_stab = CD cos(beta), CY = -CD sin(beta), tabulated over beta.
# Multilinear interpolation of that table is the only approximation; the grid bounds its
# error (checked in test_generated_tables_reproduce_the_reference_models). The brick's pitch
# damping is M = qbar S c Cmq q c / (2 V) with the total qbar (brick_aero.dml; SIM 05 reports
# exactly that moment): both databases ask for the total dynamic pressure on lift, drag and
# pitching moment (reference.longitudinal_pressure: total), so that the sphere's drag and
# the brick's Cmq stay what the DAVE-ML models say at any sideslip.

SPHERE_CD = 0.1                      # cannonball_aero.dml
SPHERE_BETA_STEP_DEG = 0.1           # interpolation error CD h^2/8 = 3.8e-7 CD
BRICK_CMQ = -1.0                     # brick_aero.dml CMQ_DAMPING, per rad


def sphere_beta_breakpoints() -> Arr:
    """Uniform sideslip grid over [-90, 90] deg."""
    n = round(180.0 / SPHERE_BETA_STEP_DEG)
    return np.radians(np.linspace(-90.0, 90.0, n + 1))


def _fmt(values: Arr) -> list[float]:
    return [float(f'{v:.15g}') for v in values]


def _table_term(coefficient: str, name: str, multiplier: str, bp: Arr, values: Arr
                ) -> dict[str, object]:
    return {'coefficient': coefficient, 'name': name, 'multiplier': multiplier,
            'axes': ['beta_rad'], 'breakpoints': {'beta_rad': _fmt(bp)},
            'values': _fmt(values)}


def _aero_doc(name: str, description: str, reference: dict[str, object],
              terms: list[dict[str, object]]) -> str:
    doc = {'schema_version': 1, 'name': name, 'description': description,
           'provenance': {'source': 'NASA/TM-2015-218675 NESC check cases, DAVE-ML models',
                          'generated_by': 'test/core/test_nesc.py --write-data'},
           'reference': reference, 'terms': terms}
    header = '# GENERATED by test/core/test_nesc.py --write-data, DO NOT EDIT\n'
    return header + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=99)


def sphere_aero_yaml() -> str:
    """The cannonball (cases 4-10): CD = 0.1 along the relative wind, no moments."""
    bp = sphere_beta_breakpoints()
    reference = {'area_m2': float(f'{0.1963495 * U.FT ** 2:.15g}'),   # SWING 0.1963495 ft2
                 'span_m': 0.5 * U.FT, 'chord_m': 0.5 * U.FT,            # the diameter
                 'moment_reference_m': [0.0, 0.0, 0.0],
                 'longitudinal_pressure': 'total'}     # drag on the total qbar (DAVE-ML)
    terms = [_table_term('CD', 'CD_wind_axes', 'one', bp, SPHERE_CD * np.cos(bp)),
             _table_term('CY', 'CY_from_wind_axis_drag', 'one', bp, -SPHERE_CD * np.sin(bp))]
    return _aero_doc('nesc_sphere', 'NESC cannonball (cannonball_aero.dml): CD = 0.1 along '
                     'the relative wind, written in stability axes; CL = CY(wind) = 0, no '
                     'moments', reference, terms)


_BRICK_REFERENCE: dict[str, object] = {
    'area_m2': float(f'{0.22222 * U.FT ** 2:.15g}'),     # SWING 0.22222 ft2
    'span_m': float(f'{0.33333 * U.FT:.15g}'),           # BSPAN 0.33333 ft (4 in)
    'chord_m': float(f'{0.66667 * U.FT:.15g}'),          # CBAR 0.66667 ft (8 in)
    'moment_reference_m': [0.0, 0.0, 0.0],               # DXCG = DYCG = DZCG = 0
    'longitudinal_pressure': 'total'}                    # DAVE-ML: the total qbar


def brick_aero_yaml() -> str:
    """The brick with rate damping (case 3); CD forced to 0 as the case prescribes."""
    terms: list[dict[str, object]] = [
        {'coefficient': 'Cl', 'name': 'Cl_p', 'multiplier': 'phat', 'value': -1.0},
        {'coefficient': 'Cl', 'name': 'Cl_r', 'multiplier': 'rhat', 'value': 0.0},
        {'coefficient': 'Cm', 'name': 'Cm_q', 'multiplier': 'qhat', 'value': BRICK_CMQ},
        {'coefficient': 'Cn', 'name': 'Cn_p', 'multiplier': 'phat', 'value': 0.0},
        {'coefficient': 'Cn', 'name': 'Cn_r', 'multiplier': 'rhat', 'value': -1.0},
    ]
    return _aero_doc('nesc_brick', 'NESC brick (brick_aero.dml, mod C) for case 3: Clp = Cmq '
                     '= Cnr = -1 per rad on p b/2V, q c/2V, r b/2V with the total airspeed; '
                     'CD forced to 0; lift and pitching moment on the total dynamic pressure',
                     _BRICK_REFERENCE, terms)


GENERATED = {BRICK_AERO: brick_aero_yaml, SPHERE_AERO: sphere_aero_yaml}


# --------------------------------------------------------------------------------------------
# Reference data
# --------------------------------------------------------------------------------------------

@functools.cache
def _csv(case: int, sim: str) -> dict[str, Arr]:
    """Columns of a reference CSV (the first of a repeated column, as sim_05 repeats vD)."""
    path = NESC_DIR / 'Atmospheric_checkcases' / CASE_DIRS[case] / f'Atmos_0{case}_sim_{sim}.csv'
    with path.open(newline='') as f:
        rows = list(csv.reader(f))
    data = np.array([[float(v) for v in row] for row in rows[1:]])
    cols: dict[str, Arr] = {}
    for k, name in enumerate(rows[0]):
        cols.setdefault(name, data[:, k])
    # sim_05 writes time in single precision: its column is exactly float32(k * 0.01 s), which
    # is why its steps look uneven (by one float32 ulp, up to 0.95 us of time error at 30 s,
    # i.e. 3e-5 deg of a 35 deg/s Euler angle). Use the sample times it rounded.
    t = cols['time']
    k = np.round(t / 0.01)
    if np.array_equal(np.float32(k * 0.01).astype(np.float64), t):
        cols['time'] = k * 0.01
    return cols


@functools.cache
def _consensus() -> dict[tuple[str, str], dict[str, float]]:
    """consensus_spread.txt: (case directory, signal) -> {sim: max |sim - SIM 05|}."""
    out: dict[tuple[str, str], dict[str, float]] = {}
    case = ''
    for line in (NESC_DIR / 'consensus_spread.txt').read_text().splitlines():
        if line.startswith('=='):
            case = line.split()[1]
        elif 'maxdiff' in line:
            signal = line.split()[0]
            pairs = re.findall(r'(\d\d):(\S+)', line.split('maxdiff')[1])
            out[(case, signal)] = {s: float(v) for s, v in pairs}
    return out


def _wrap_deg(a: Arr) -> Arr:
    return (a + 180.0) % 360.0 - 180.0


def _interp_ref(t_ref: Arr, y_ref: Arr, t: Arr, angle: bool) -> Arr:
    if angle:   # interpolate the unwrapped angle, as the spread file does ("angles wrapped")
        return np.degrees(np.interp(t, t_ref, np.unwrap(np.radians(y_ref))))
    return np.interp(t, t_ref, y_ref)


def _spread(case: int, signal: str) -> dict[str, float]:
    """The spread of SIM 04 and SIM 06 about SIM 05 for one signal.

    Read from consensus_spread.txt where it lists the signal; otherwise computed the same way
    (SIM 05 interpolated onto the other tool's time points, largest absolute difference).
    """
    known = _consensus().get((CASE_DIRS[case], signal))
    if known is not None:
        return known
    ref = _csv(case, '05')
    out = {}
    for sim in ('04', '06'):
        other = _csv(case, sim)
        if signal in other:
            out[sim] = float(np.max(np.abs(other[signal] - _interp_ref(
                ref['time'], ref[signal], other['time'], False))))
    return out


# --------------------------------------------------------------------------------------------
# Running the core
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Run:
    """Time history of one run of the core, as the core reports it (SI)."""

    time_s: Arr
    x: Arr            # state rows (layout.py)
    beta_rad: Arr
    mach: Arr
    qbar_pa: Arr

    def altitude_ft(self) -> Arr:
        """Height above the runway at elevation 0, i.e. above the Earth model's surface."""
        return -self.x[:, L.X_P_RWY_M + 2] / U.FT

    def v_down_ftps(self) -> Arr:
        """Vertical velocity (down positive) from the body-axis ground velocity."""
        dcm = _dcm_body_from_ned(*self.x[:, L.X_EULER_RAD:L.X_EULER_RAD + 3].T)
        v = self.x[:, L.X_V_BODY_MPS:L.X_V_BODY_MPS + 3]
        return np.einsum('nj,nj->n', dcm[:, :, 2], v) / U.FT


def _x0(h_m: float, rates_radps: tuple[float, float, float],
        euler_rad: tuple[float, float, float] = (0.0, 0.0, 0.0),
        v_body_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Arr:
    """Rigid-body state (a vehicle without legs): at height h over the runway origin."""
    x0 = np.zeros(L.NX_RIGID)
    x0[L.X_P_RWY_M + 2] = -h_m
    x0[L.X_V_BODY_MPS:L.X_V_BODY_MPS + 3] = v_body_mps
    x0[L.X_EULER_RAD:L.X_EULER_RAD + 3] = euler_rad
    x0[L.X_OMEGA_BODY_RADPS:L.X_OMEGA_BODY_RADPS + 3] = rates_radps
    return x0


def _run(aircraft: Aircraft, options: ModelOptions, x0: Arr, dt_s: float, t_end_s: float,
         wind: WindSample | None = None) -> Run:
    """Step the simulation from x0 to t_end (zero commands), recording every step."""
    sim = Simulation(aircraft, options, dt_s, x0, np.zeros(L.N_ACT))
    if wind is not None:
        sim.set_wind(wind)
    outputs = [sim.output()]
    xs = [sim.x.copy()]
    for _ in range(round(t_end_s / dt_s)):
        outputs.append(sim.step())
        xs.append(sim.x.copy())
    return Run(time_s=dt_s * np.arange(len(xs)), x=np.array(xs),
               beta_rad=np.array([o.air.beta_rad for o in outputs]),
               mach=np.array([o.air.mach for o in outputs]),
               qbar_pa=np.array([o.air.qbar_pa for o in outputs]))


def _dcm_body_from_ned(phi: Arr, theta: Arr, psi: Arr) -> Arr:
    """3-2-1 DCMs, shape (n, 3, 3); v_body = dcm @ v_ned."""
    cph, sph = np.cos(phi), np.sin(phi)
    cth, sth = np.cos(theta), np.sin(theta)
    cps, sps = np.cos(psi), np.sin(psi)
    return np.stack([
        np.stack([cth * cps, cth * sps, -sth], -1),
        np.stack([sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth], -1),
        np.stack([cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth], -1),
    ], -2)


def _euler_from_dcm(m: Arr) -> tuple[Arr, Arr, Arr]:
    return (np.arctan2(m[..., 1, 2], m[..., 2, 2]), np.arcsin(np.clip(-m[..., 0, 2], -1, 1)),
            np.arctan2(m[..., 0, 1], m[..., 0, 0]))


def _dcm_ned_from_eci(lat_rad: Arr, lon_celestial_rad: Arr) -> Arr:
    """Local NED axes in ECI components, shape (n, 3, 3); v_ned = dcm @ v_eci."""
    sl, cl = np.sin(lat_rad), np.cos(lat_rad)
    so, co = np.sin(lon_celestial_rad), np.cos(lon_celestial_rad)
    zero = np.zeros_like(lat_rad)
    return np.stack([np.stack([-sl * co, -sl * so, cl], -1),
                     np.stack([-so, co, zero], -1),
                     np.stack([-cl * co, -cl * so, -sl], -1)], -2)


def _compare(case: int, signal: str, t: Arr, ours: Arr, ref: Arr | None = None
             ) -> tuple[float, float, str]:
    """Largest |ours - SIM 05| over the run, the tolerance (largest spread) and a message."""
    sim05 = _csv(case, '05')
    angle = signal.startswith('eulerAngle')
    y_ref = _interp_ref(sim05['time'], sim05[signal] if ref is None else ref, t, angle)
    err = _wrap_deg(ours - y_ref) if angle else ours - y_ref
    k = int(np.argmax(np.abs(err)))
    spread = _spread(case, signal)
    tol = max(spread.values())
    spread_text = ', '.join(f'SIM {s} {v:.3g}' for s, v in spread.items())
    msg = (f'case {case} {signal}: max |ours - SIM 05| = {abs(err[k]):.3g} at t = {t[k]:.2f} s;'
           f' spread {spread_text}')
    return abs(float(err[k])), tol, msg


# --------------------------------------------------------------------------------------------
# Generated files
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize('path', list(GENERATED), ids=lambda p: p.name)
def test_generated_aero_tables_match_their_generator(path: Path) -> None:
    """The committed generated aero files hold what the generator writes now."""
    assert yaml.safe_load(path.read_text()) == yaml.safe_load(GENERATED[path]()), (
        f'{path.name} is stale; run python test/core/test_nesc.py --write-data')


def test_generated_tables_reproduce_the_reference_models() -> None:
    """The stability-axis tables give the DAVE-ML forces and moments to their grid error.

    Sphere: drag along the relative wind, CD_stab = CD cos(beta), CY = -CD sin(beta), to the
    interpolation bound CD h^2/8. Brick: Cm = Cmq qhat at every sideslip, on the total
    dynamic pressure.
    """
    sphere = load_aircraft(SPHERE).aero
    brick = load_aircraft(BRICK).aero
    h = math.radians(SPHERE_BETA_STEP_DEG)
    beta_max = math.radians(89.0)
    rng = np.random.default_rng(4)
    for beta in np.concatenate([[0.0, -math.pi / 2, math.pi / 2],
                                rng.uniform(-math.pi / 2, math.pi / 2, 60)]):
        c = sphere.evaluate(beta_rad=beta, alpha_rad=rng.uniform(-math.pi, math.pi))
        assert abs(c['CD'] - SPHERE_CD * math.cos(beta)) <= SPHERE_CD * h * h / 8, beta
        assert abs(c['CY'] + SPHERE_CD * math.sin(beta)) <= SPHERE_CD * h * h / 8, beta
        assert c['CL'] == c['Cl'] == c['Cm'] == c['Cn'] == 0.0
    for beta in np.concatenate([[0.0, -beta_max, beta_max],
                                rng.uniform(-beta_max, beta_max, 60)]):
        c = brick.evaluate(beta_rad=beta, qhat=1.0)
        assert c['Cm'] == BRICK_CMQ, beta
        c = brick.evaluate(beta_rad=beta, phat=1.0, rhat=1.0)
        assert (c['Cl'], c['Cn'], c['CL'], c['CD'], c['CY']) == (-1.0, -1.0, 0.0, 0.0, 0.0)
    assert brick.reference.longitudinal_pressure == 'total'


def test_the_model_is_finite_at_exactly_zero_airspeed() -> None:
    """At t = 0 of the drops V = 0: the rate terms are large (p b / 2 vmin) but multiply
    qbar = 0, so the aero moment is exactly zero and the first step is finite."""
    sim = Simulation(load_aircraft(BRICK), ModelOptions(ground_effect=False,
                                                        regularising_speed_mps=V_REG_MPS),
                     DT_S, _x0(H0_FT * U.FT, tuple(np.radians(RATES0_DEGPS))),
                     np.zeros(L.N_ACT))
    moment = sim.y[L.Y_MOMENT_AERO_BODY_NM:L.Y_MOMENT_AERO_BODY_NM + 3]
    assert np.all(moment == 0.0), moment
    sim.step()
    assert np.all(np.isfinite(sim.x)) and np.all(np.isfinite(sim.y))


# --------------------------------------------------------------------------------------------
# Analytic checks of the rigid body
# --------------------------------------------------------------------------------------------

def _zero_aero_brick() -> Aircraft:
    return load_aircraft(BRICK, aero=BRICK_NO_DAMPING_AERO)


@pytest.mark.parametrize('dt_s', [0.1, 0.01, 0.001])
def test_free_fall_in_vacuum_is_exact_to_round_off(dt_s: float) -> None:
    """No aero, constant gravity, a fixed tilted attitude and an initial velocity.

    p_ned(t) = p0 + v0_ned t + g t^2/2 z and v_body(t) = v0_body + dcm_body_from_ned g z t.
    The solution is a polynomial of degree 2, which RK4 integrates without truncation error,
    so only round-off remains: at most one rounding of the largest value per step,
    n eps max|y|.
    """
    euler = (0.3, -0.4, 2.0)
    v0_body = (30.0, -5.0, 2.0)
    t_end = 10.0
    options = ModelOptions(ground_effect=False, gravity_model='constant',
                           regularising_speed_mps=V_REG_MPS)
    g = options.gravity_mps2
    x0 = _x0(2000.0, (0.0, 0.0, 0.0), euler, v0_body)
    run = _run(_zero_aero_brick(), options, x0, dt_s, t_end)
    t = run.time_s
    dcm = _dcm_body_from_ned(*np.array(euler)[:, None])[0]
    p_ref = x0[0:3] + np.outer(t, dcm.T @ v0_body) + np.outer(0.5 * g * t ** 2, [0.0, 0.0, 1.0])
    v_ref = np.array(v0_body) + np.outer(t, dcm @ [0.0, 0.0, g])
    n = len(t) - 1
    eps = np.finfo(float).eps
    for label, ours, ref in (('position m', run.x[:, 0:3], p_ref),
                             ('velocity m/s', run.x[:, 3:6], v_ref)):
        err = np.abs(ours - ref).max()
        tol = n * eps * np.abs(ref).max()
        assert err <= tol, f'dt {dt_s} s, {label}: error {err:.3g} > n eps max|y| = {tol:.3g}'
    # attitude and rates are untouched: there is no moment
    assert np.array_equal(run.x[:, 6:12], np.tile(x0[6:12], (n + 1, 1)))


def _torque_free_errors(dt_s: float, t_end_s: float) -> tuple[float, float]:
    """Largest relative drift of T and of the inertial angular-momentum vector."""
    aircraft = _zero_aero_brick()
    inertia = np.diag(aircraft.inertia_kgm2[:3])
    options = ModelOptions(ground_effect=False, regularising_speed_mps=V_REG_MPS)
    run = _run(aircraft, options, _x0(20000.0, tuple(np.radians(RATES0_DEGPS))), dt_s, t_end_s)
    omega = run.x[:, L.X_OMEGA_BODY_RADPS:L.X_OMEGA_BODY_RADPS + 3]
    dcm = _dcm_body_from_ned(*run.x[:, L.X_EULER_RAD:L.X_EULER_RAD + 3].T)
    energy = 0.5 * np.einsum('ni,ij,nj->n', omega, inertia, omega)
    h_ned = np.einsum('nji,nj->ni', dcm, omega @ inertia)
    return (float(np.abs(energy / energy[0] - 1.0).max()),
            float(np.linalg.norm(h_ned - h_ned[0], axis=1).max() / np.linalg.norm(h_ned[0])))


def test_torque_free_asymmetric_body_conserves_energy_and_angular_momentum() -> None:
    """The brick (Ixx < Iyy < Izz) without aero: T and the inertial vector h are conserved.

    The only error is RK4 truncation. For motion at angular rate w (here |w0| = 37 deg/s)
    RK4 errs per step by (w dt)^5/120 in phase and by (w dt)^6/72 in squared amplitude (the
    series of its amplification factor for y' = i w y), so over t the direction of h drifts by
    about w t (w dt)^4/120 and the energy by w t (w dt)^5/72: 3.0e-10 and 3.2e-12 for
    dt = 0.01 s over 30 s. Those are the tolerances. The drift must also fall 16-fold when dt
    halves, which shows it is truncation error (a wrong gyroscopic term would not converge).
    """
    dt, t_end = 0.01, 30.0
    w_dt = np.linalg.norm(np.radians(RATES0_DEGPS)) * dt
    w_t = np.linalg.norm(np.radians(RATES0_DEGPS)) * t_end
    tol_h = w_t * w_dt ** 4 / 120.0
    tol_energy = w_t * w_dt ** 5 / 72.0
    e_energy, e_h = _torque_free_errors(dt, t_end)
    assert e_energy <= tol_energy, f'energy drift {e_energy:.3g} > {tol_energy:.3g}'
    assert e_h <= tol_h, f'|h - h0| / |h0| = {e_h:.3g} > {tol_h:.3g}'
    e_energy2, e_h2 = _torque_free_errors(2.0 * dt, t_end)
    for label, coarse, fine in (('energy', e_energy2, e_energy), ('h', e_h2, e_h)):
        assert 12.0 <= coarse / fine <= 20.0, f'{label}: error ratio {coarse / fine:.3g} != 16'


# --------------------------------------------------------------------------------------------
# NESC cases 2 and 3: the tumbling brick
# --------------------------------------------------------------------------------------------
# Cases 2-3 are flown over the rotating WGS-84 Earth at the equator (lat = lon = 0), the
# brick released at rest relative to the Earth. Three things of that environment matter:
# - Gravity. The apparent gravity at the equator is radial: the J2 gravitation
#   mu/r^2 (1 + 1.5 J2 (re/r)^2) minus the centrifugal w^2 r. The core's inverse-square
#   model g0 (R/(R+h))^2 takes it exactly in value and slope at the middle of the fall
#   (22 800 ft) when R = -2 g/g' - h_mid, g0 = g(h_mid) ((R + h_mid)/R)^2; the remaining
#   curvature difference is below 9e-8 ft/s^2 over 15 000-30 000 ft (4e-5 ft in 30 s).
# - Attitude. The NESC Euler angles are relative to the local NED frame, which turns with the
#   Earth about the local north axis (w t = 0.125 deg in 30 s), while ours are relative to a
#   non-rotating NED frame, the initial one. The reference attitude is converted:
#   C_body_ned0 = C_body_ned(t) C_ned(t)_eci C_ned0_eci^T, the NED frames from the CSV's
#   latitude and longitude with the celestial longitude lon + w t (ECI = ECEF at t = 0).
#   Body rates in both are inertial and need nothing.
# - The air mass turns with the Earth. SIM 05 damps the brick's rates relative to the air,
#   so its rates tend to the Earth's rate (0.00418 deg/s at 30 s), not to zero as SIM 04's
#   do (that is the whole SIM 04 rate spread of case 3). The core takes the air's angular
#   velocity as a gust rate: (w, 0, 0) in the runway (initial NED) frame.
# Translation: the flat Earth leaves out the Coriolis acceleration. The brick drifts east at
# vE = w g t^2 (2.1 ft/s at 30 s) relative to the Earth; the vertical Coriolis component
# 2 w vE lifts it, so SIM 05 falls slower by 2/3 w^2 g t^3 (0.0031 ft/s) and less far by
# w^2 g t^4 / 6 (0.023 ft at 30 s), far outside the spread (7e-4 ft, 2.5e-5 ft/s). That term
# is the physics the core lacks; beyond it, the difference must be within the spread. The
# eastward drift changes the airspeed by vE^2/(2V), 2e-6 of it, which the damping does not see.

def _equator_gravity(h_mid_ft: float = 22800.0) -> tuple[float, float]:
    """(g0 m/s^2, R m) of the inverse-square model matching the equatorial apparent gravity."""
    def g(h: float) -> float:
        r = RE_WGS84_FT + h
        return (MU_FT3PS2 / r ** 2 * (1.0 + 1.5 * J2 * (RE_WGS84_FT / r) ** 2)
                - OMEGA_EARTH_RADPS ** 2 * r)

    def dg(h: float) -> float:
        r = RE_WGS84_FT + h
        return (-2.0 * MU_FT3PS2 / r ** 3 - 6.0 * J2 * MU_FT3PS2 * RE_WGS84_FT ** 2 / r ** 5
                - OMEGA_EARTH_RADPS ** 2)

    radius_ft = -2.0 * g(h_mid_ft) / dg(h_mid_ft) - h_mid_ft
    g0_ftps2 = g(h_mid_ft) * ((radius_ft + h_mid_ft) / radius_ft) ** 2
    return g0_ftps2 * U.FT, radius_ft * U.FT


@functools.cache
def _brick_run(case: int) -> Run:
    g0, radius = _equator_gravity()
    options = ModelOptions(ground_effect=False, gravity_model='inverse_square',
                           gravity_mps2=g0, earth_radius_m=radius, runway_elevation_m=0.0,
                           regularising_speed_mps=V_REG_MPS)
    aircraft = load_aircraft(BRICK, aero=BRICK_NO_DAMPING_AERO if case == 2 else None)
    air = WindSample(gust_rate_radps=(OMEGA_EARTH_RADPS, 0.0, 0.0))
    return _run(aircraft, options, _x0(H0_FT * U.FT, tuple(np.radians(RATES0_DEGPS))),
                DT_S, T_END_S, air)


@functools.cache
def _brick_reference_euler_deg(case: int) -> dict[str, Arr]:
    """SIM 05's attitude relative to the initial (inertial) NED frame."""
    ref = _csv(case, '05')
    dcm_body_ned = _dcm_body_from_ned(*(np.radians(ref[f'eulerAngle_deg_{a}'])
                                        for a in ('Roll', 'Pitch', 'Yaw')))
    ned_eci = _dcm_ned_from_eci(np.radians(ref['latitude_deg']),
                                np.radians(ref['longitude_deg'])
                                + OMEGA_EARTH_RADPS * ref['time'])
    phi, theta, psi = _euler_from_dcm(dcm_body_ned @ ned_eci @ ned_eci[0].T)
    return {'Roll': np.degrees(phi), 'Pitch': np.degrees(theta), 'Yaw': np.degrees(psi)}


BRICK_SIGNALS = [f'eulerAngle_deg_{a}' for a in ('Roll', 'Pitch', 'Yaw')] + \
    [f'bodyAngularRateWrtEi_deg_s_{a}' for a in ('Roll', 'Pitch', 'Yaw')]


@pytest.mark.parametrize('case', [2, 3])
@pytest.mark.parametrize('signal', BRICK_SIGNALS)
def test_nesc_brick_attitude_and_rates_within_the_spread(case: int, signal: str) -> None:
    """Cases 2-3: Euler angles (inertial NED) and inertial body rates against SIM 05."""
    run = _brick_run(case)
    axis = signal.rsplit('_', 1)[1]
    k = ('Roll', 'Pitch', 'Yaw').index(axis)
    if signal.startswith('euler'):
        ours = np.degrees(run.x[:, L.X_EULER_RAD + k])
        ref = _brick_reference_euler_deg(case)[axis]
    else:
        ours = np.degrees(run.x[:, L.X_OMEGA_BODY_RADPS + k])
        ref = None
    err, tol, msg = _compare(case, signal, run.time_s, ours, ref)
    assert err <= tol, msg


@pytest.mark.parametrize('case', [2, 3])
@pytest.mark.parametrize('signal', ['altitudeMsl_ft', 'feVelocity_ft_s_Z'])
def test_nesc_brick_translation_differs_by_the_coriolis_term_only(case: int,
                                                                  signal: str) -> None:
    """Cases 2-3: altitude and vD equal SIM 05 minus the Coriolis term, within the spread."""
    run = _brick_run(case)
    t = run.time_s
    g0_ftps2 = _equator_gravity()[0] / U.FT
    w2g = OMEGA_EARTH_RADPS ** 2 * g0_ftps2
    if signal == 'altitudeMsl_ft':
        coriolis = w2g * t ** 4 / 6.0           # SIM 05 is higher by this
        ours = run.altitude_ft() + coriolis
    else:
        coriolis = 2.0 * w2g * t ** 3 / 3.0     # SIM 05 falls slower by this
        ours = run.v_down_ftps() - coriolis
    err, tol, msg = _compare(case, signal, t, ours)
    assert err <= tol, f'{msg} (after removing the Coriolis term, {coriolis[-1]:.3g} at 30 s)'


# --------------------------------------------------------------------------------------------
# NESC case 4: sphere dropped over a non-rotating round Earth
# --------------------------------------------------------------------------------------------
# The sphere falls radially from rest, so the flat Earth with g = mu/R^2 (R/(R+h))^2 over a
# runway at the sphere's surface is the same one-dimensional problem, and the local NED frame
# does not turn (no Earth rotation, no horizontal motion): every signal compares directly.

@functools.cache
def _sphere_run() -> Run:
    radius = R_SPHERE_FT * U.FT
    options = ModelOptions(ground_effect=False, gravity_model='inverse_square',
                           gravity_mps2=MU_FT3PS2 * U.FT ** 3 / radius ** 2,
                           earth_radius_m=radius, runway_elevation_m=0.0,
                           regularising_speed_mps=V_REG_MPS)
    return _run(load_aircraft(SPHERE), options,
                _x0(H0_FT * U.FT, tuple(np.radians(RATES0_DEGPS))), DT_S, T_END_S)


def _sphere_signal(signal: str) -> Arr:
    run = _sphere_run()
    if signal == 'altitudeMsl_ft':
        return run.altitude_ft()
    if signal == 'feVelocity_ft_s_Z':
        return run.v_down_ftps()
    if signal == 'mach':
        return run.mach
    if signal == 'dynamicPressure_lbf_ft2':
        return run.qbar_pa / U.PSF
    if signal == 'airDensity_slug_ft3':
        return np.array([atmosphere(h).density_kgpm3 for h in run.altitude_ft() * U.FT]) \
            / (U.SLUG / U.FT ** 3)
    axis = ('Roll', 'Pitch', 'Yaw').index(signal.rsplit('_', 1)[1])
    offset = L.X_EULER_RAD if signal.startswith('euler') else L.X_OMEGA_BODY_RADPS
    return np.degrees(run.x[:, offset + axis])


SPHERE_SIGNALS = ['altitudeMsl_ft', 'feVelocity_ft_s_Z', 'mach', 'dynamicPressure_lbf_ft2',
                  'airDensity_slug_ft3'] + BRICK_SIGNALS


@pytest.mark.parametrize('signal', SPHERE_SIGNALS)
def test_nesc_sphere_within_the_spread(signal: str) -> None:
    """Case 4: translation, air data, attitude and the constant body rates against SIM 05."""
    err, tol, msg = _compare(4, signal, _sphere_run().time_s, _sphere_signal(signal))
    assert err <= tol, msg


if __name__ == '__main__':
    if sys.argv[1:] == ['--write-data']:
        for path, make in GENERATED.items():
            path.write_text(make())
            print(f'wrote {path}')
    else:
        sys.exit('usage: python test/core/test_nesc.py --write-data')

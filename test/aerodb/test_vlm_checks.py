"""The vortex-lattice solver against analytic and classic results.

- Elliptic wing: lift slope against Helmbold's lifting-surface formula
  ``2 pi A / (2 + sqrt(A^2 + 4))`` (and below lifting-line theory ``2 pi A / (A + 2)``);
  Trefftz-plane induced drag against ``CL^2 / (pi A)`` (span efficiency 1), converging with
  the number of strips; an elliptic span loading; near-field and Trefftz lift agree.
- Prandtl-Glauert: the lift slope grows as Helmbold's formula with A beta.
- Image method: at a very large height the ground changes nothing; a changed height
  changes the result (no cached factorisation survives it); a flat elliptic wing's induced
  drag factor follows Wieselsberger's fit (NACA TM-77, as quoted by Nicolai & Carichner)
  and Digital Datcom's GRDEFF where the fit is valid.
- Linearisation: the alpha derivative equals the finite difference of pitched solves; the
  elevator's linearised boundary condition equals a finite difference of solves with the
  elevator normals turned.
- Symmetry: no side force, rolling or yawing moment without sideslip, roll or yaw rate or
  antisymmetric controls (also near the ground, pitched, with flaps); the symmetric and
  antisymmetric derivatives decouple; a banked wing near the ground rolls back level.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from terminal_sim_ros.aerodb.build import make_solver
from terminal_sim_ros.aerodb.geometry import load_geometry
from terminal_sim_ros.aerodb.lattice import build_lattice
from terminal_sim_ros.aerodb.vlm import COEFS, PARAMS, LatticeSolver

from aerodb_helpers import NAVION_GEOMETRY, elliptic_geometry

DEG = math.pi / 180.0
I = {c: i for i, c in enumerate(COEFS)}  # noqa: E741 - beside P, the index of each coefficient
P = {p: i for i, p in enumerate(PARAMS)}


def helmbold(aspect: float, beta: float = 1.0) -> float:
    """Helmbold's lift slope of a straight wing, compressible form (A -> A beta)."""
    ab = aspect * beta
    return 2.0 * math.pi * aspect / (2.0 + math.sqrt(ab * ab + 4.0))


def _solver(aspect: float, n_sections: int = 41, n_chord: int = 4) -> LatticeSolver:
    g = elliptic_geometry(aspect, n_sections, n_chord)
    return LatticeSolver(g, build_lattice(g))


@pytest.mark.parametrize('aspect', [6.0, 8.0, 12.0])
def test_elliptic_wing_lift_slope(aspect: float) -> None:
    """Measured (40 strips x 4 panels): -1.8 % (A 6), -2.1 % (A 8), -1.2 % (A 12) from
    Helmbold; always below lifting-line theory."""
    r = _solver(aspect).solve(2.0 * DEG, None, 0.0)[0]
    cla = r.derivatives[I['CL'], P['alpha']]
    assert cla == pytest.approx(helmbold(aspect), rel=0.03), f'A {aspect}'
    assert cla < 2.0 * math.pi * aspect / (aspect + 2.0)


def test_elliptic_wing_induced_drag_is_elliptic_and_converges() -> None:
    """Span efficiency from the Trefftz plane: 1.015 with 40 strips, 1.007 with 80, 1.003
    with 160 (discretisation error halving with the strip width)."""
    errors = []
    for n in (41, 81, 161):
        r = _solver(8.0, n, 1).solve(0.5 * DEG, None, 0.0)[0]
        cl, cd = r.coefficients[I['CL']], r.coefficients[I['CD']]
        e = cl * cl / (math.pi * 8.0 * cd)
        errors.append(abs(e - 1.0))
        # near-field (Kutta-Joukowski) and Trefftz-plane lift agree
        assert r.cl_trefftz == pytest.approx(cl, rel=5e-3)
    assert errors[0] < 0.02
    assert errors[2] < 0.005
    assert errors[0] > errors[1] > errors[2]


def test_elliptic_wing_span_loading_is_elliptic() -> None:
    """Strip circulation against a best-fit G0 sqrt(1 - (2y/b)^2): within 3.5 % inboard of
    90 % span (measured 3.0 %, at 90 % span; trapezoidal panels on an elliptic planform)."""
    s = _solver(8.0, 41, 4)
    r = s.solve(2.0 * DEG, None, 0.0)[0]
    y = s.lat.mid_m[:, 1]
    strips = np.unique(np.round(y, 9))
    gam = np.array([r.gamma[np.isclose(y, v)].sum() for v in strips])
    eta = 2.0 * strips / s.geom.span_m
    inner = np.abs(eta) < 0.9
    shape = np.sqrt(1.0 - eta[inner] ** 2)
    g0 = float(gam[inner] @ shape / (shape @ shape))
    dev = np.abs(gam[inner] / (g0 * shape) - 1.0)
    assert dev.max() < 0.035


def test_prandtl_glauert_lift_slope() -> None:
    """CLa(M 0.5)/CLa(0): 1.097 measured, Helmbold with A beta gives 1.112."""
    s = _solver(8.0, 41, 2)
    r0 = s.solve(1.0 * DEG, None, 0.0)[0].derivatives[I['CL'], P['alpha']]
    r5 = s.solve(1.0 * DEG, None, 0.5)[0].derivatives[I['CL'], P['alpha']]
    beta = math.sqrt(1.0 - 0.25)
    assert r5 / r0 == pytest.approx(helmbold(8.0, beta) / helmbold(8.0), rel=0.025)
    assert 1.0 < r5 / r0 < 1.0 / beta


def test_alpha_derivative_equals_pitched_finite_difference() -> None:
    """The free-stream-rotation derivative against pitching the wing by +-0.06 deg: CL,
    CD, Cm within 0.5 % (measured 0.2 %)."""
    s = _solver(6.0, 41, 2)
    a, e = 4.0 * DEG, 1e-3
    r = s.solve(a, None, 0.0)[0]
    hi = s.solve(a + e, None, 0.0)[0].coefficients
    lo = s.solve(a - e, None, 0.0)[0].coefficients
    for c in ('CL', 'CD', 'Cm'):
        fd = (hi[I[c]] - lo[I[c]]) / (2.0 * e)
        assert r.derivatives[I[c], P['alpha']] == pytest.approx(fd, rel=5e-3), c


def test_a_very_high_ground_is_free_air() -> None:
    """At h/b = 100 the image changes coefficients and derivatives by < 1e-5."""
    s = _solver(6.0, 41, 2)
    free = s.solve(4.0 * DEG, None, 0.1)[0]
    high = s.solve(4.0 * DEG, 100.0 * s.geom.span_m, 0.1)[0]
    np.testing.assert_allclose(high.coefficients, free.coefficients, atol=1e-5)
    np.testing.assert_allclose(high.derivatives, free.derivatives, atol=1e-5)


def test_a_changed_height_changes_the_result() -> None:
    """No cached factorisation survives a new height."""
    s = _solver(6.0, 41, 2)
    r2 = s.solve(4.0 * DEG, 0.2 * s.geom.span_m, 0.0)[0]
    r3 = s.solve(4.0 * DEG, 0.3 * s.geom.span_m, 0.0)[0]
    r2b = s.solve(4.0 * DEG, 0.2 * s.geom.span_m, 0.0)[0]
    assert abs(r2.coefficients[0] / r3.coefficients[0] - 1.0) > 0.03
    np.testing.assert_array_equal(r2.coefficients, r2b.coefficients)


@pytest.mark.parametrize('hb', [0.1, 0.2, 0.3])
def test_flat_wing_induced_drag_factor_follows_wieselsberger(hb: float) -> None:
    """phi = CDi_ground / CDi_free at the same CL for a flat elliptic A = 6 wing at 4 deg.
    Measured 0.495, 0.702, 0.808; Wieselsberger's fit 0.515, 0.709, 0.815, GRDEFF 0.513,
    0.707, 0.813; McCormick's (much weaker) 0.72, 0.91, 0.96 is excluded."""
    s = _solver(6.0, 41, 2)
    free = s.solve(4.0 * DEG, None, 0.0)[0].coefficients
    gr = s.solve(4.0 * DEG, hb * s.geom.span_m, 0.0)[0].coefficients
    phi = (gr[I['CD']] / gr[I['CL']] ** 2) / (free[I['CD']] / free[I['CL']] ** 2)
    wiesel = 1.0 - (1.0 - 1.32 * hb) / (1.05 + 7.4 * hb)
    mccormick = (16.0 * hb) ** 2 / (1.0 + (16.0 * hb) ** 2)
    assert phi == pytest.approx(wiesel, abs=0.03)
    assert phi < mccormick - 0.1
    assert gr[I['CL']] > free[I['CL']]


def test_effects_at_one_span_are_small() -> None:
    """At h/b = 1 the lift rises 0.65 % and the induced drag falls 2.9 % (the image is two
    spans away; NASA TN D-6053 reports ground effect above one span)."""
    s = _solver(6.0, 41, 2)
    free = s.solve(4.0 * DEG, None, 0.0)[0].coefficients
    one = s.solve(4.0 * DEG, s.geom.span_m, 0.0)[0].coefficients
    assert 0.0 < one[I['CL']] / free[I['CL']] - 1.0 < 0.01
    assert 0.0 < 1.0 - (one[I['CD']] / one[I['CL']] ** 2) / (free[I['CD']]
                                                           / free[I['CL']] ** 2) < 0.04


# --- the Navion lattice -----------------------------------------------------------------------

@pytest.fixture(scope='module')
def navion() -> LatticeSolver:
    return make_solver(load_geometry(NAVION_GEOMETRY))


def test_no_lateral_loads_without_asymmetry(navion: LatticeSolver) -> None:
    """Pitched 6 deg at h/b 0.1 with 30 deg flaps: CY, Cl, Cn vanish; the symmetric
    parameters give no lateral derivative and the antisymmetric ones no longitudinal one."""
    rs = navion.solve(6.0 * DEG, 0.1 * navion.geom.span_m, 0.12, (0.0, 30.0 * DEG))
    sym = [P[p] for p in ('alpha', 'qhat', 'tail_alpha', 'elevator')]
    anti = [P[p] for p in ('beta', 'phat', 'rhat', 'aileron', 'rudder')]
    lon = [I[c] for c in ('CL', 'CD', 'Cm')]
    lat = [I[c] for c in ('CY', 'Cl', 'Cn')]
    for r in rs:
        scale = abs(r.coefficients[I['CL']])
        assert np.all(np.abs(r.coefficients[lat]) < 1e-12 * scale)
        assert np.all(np.abs(r.derivatives[np.ix_(lat, sym)]) < 1e-10)
        assert np.all(np.abs(r.derivatives[np.ix_(lon, anti)]) < 1e-10)
        # an antisymmetric control squared is symmetric: no lateral second-order term
        assert np.all(np.abs(r.control_quadratic[np.ix_(lat, [1, 2])]) < 1e-10)
        # and the decoupled derivatives are there
        assert abs(r.derivatives[I['Cl'], P['aileron']]) > 0.1
        assert abs(r.derivatives[I['Cm'], P['elevator']]) > 1.0


def test_navion_signs(navion: LatticeSolver) -> None:
    """Signs of the lattice derivatives (body axes, the database's conventions: elevator
    and flap trailing edge down, aileron right trailing edge down, rudder trailing edge
    left positive)."""
    r = navion.solve(3.0 * DEG, None, 0.12)[0]
    d = r.derivatives
    expect = {('CL', 'alpha'): 1, ('Cm', 'alpha'): -1, ('CL', 'qhat'): 1, ('Cm', 'qhat'): -1,
              ('CY', 'beta'): -1, ('Cl', 'beta'): -1, ('Cn', 'beta'): 1, ('Cl', 'phat'): -1,
              ('Cn', 'phat'): -1, ('Cl', 'rhat'): 1, ('Cn', 'rhat'): -1,
              ('CL', 'elevator'): 1, ('Cm', 'elevator'): -1, ('Cl', 'aileron'): -1,
              ('Cn', 'aileron'): 1, ('CY', 'rudder'): 1, ('Cn', 'rudder'): -1,
              ('Cl', 'rudder'): 1, ('CL', 'tail_alpha'): 1, ('Cm', 'tail_alpha'): -1}
    for (c, p), sign in expect.items():
        assert np.sign(d[I[c], P[p]]) == sign, f'd{c}/d{p} = {d[I[c], P[p]]:+.4f}'
    assert 0.3 < r.downwash_slope < 0.6


def test_elevator_linearisation_matches_turned_normals(navion: LatticeSolver) -> None:
    """dC/d(elevator) from the linearised boundary condition against a central difference
    of full solves with the elevator panels' normals turned by +-0.5 deg: within 1 %."""
    g = navion.geom
    lat = navion.lat
    e = 0.5 * DEG
    res = {}
    for sgn in (1.0, -1.0):
        turned = dataclasses.replace(lat, theta0_rad=lat.theta0_rad
                                     + sgn * e * lat.gains['elevator'])
        s = LatticeSolver(g, turned, body_points_m=navion.body_points_m)
        res[sgn] = s.solve(3.0 * DEG, 0.3 * g.span_m, 0.12, wake_relaxation=False)[0]
    base = navion.solve(3.0 * DEG, 0.3 * g.span_m, 0.12, wake_relaxation=False)[0]
    for c in ('CL', 'Cm', 'CD'):
        fd = (res[1.0].coefficients[I[c]] - res[-1.0].coefficients[I[c]]) / (2.0 * e)
        assert base.derivatives[I[c], P['elevator']] == pytest.approx(fd, rel=0.01), c
    # and the second-order term reproduces the curvature of the drag
    curv = (res[1.0].coefficients[I['CD']] + res[-1.0].coefficients[I['CD']]
            - 2.0 * base.coefficients[I['CD']]) / (e * e)
    assert base.control_quadratic[I['CD'], 0] == pytest.approx(0.5 * curv, rel=0.05)


def test_banked_near_the_ground_rolls_back_level(navion: LatticeSolver) -> None:
    """Right wing down 5 deg at h/b 0.12: the lower wing gains lift, the rolling moment
    (over the same bank in free air) is left-wing-down (negative)."""
    g = navion.geom
    ground = navion.solve(4.0 * DEG, 0.12 * g.span_m, 0.12, phi_rad=5.0 * DEG)[0]
    free = navion.solve(4.0 * DEG, None, 0.12, phi_rad=5.0 * DEG)[0]
    level = navion.solve(4.0 * DEG, 0.12 * g.span_m, 0.12)[0]
    assert ground.coefficients[I['Cl']] - free.coefficients[I['Cl']] < -1e-3
    assert abs(level.coefficients[I['Cl']]) < 1e-12

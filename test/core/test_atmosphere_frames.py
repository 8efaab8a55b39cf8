"""The standard atmosphere against the published tables, and the frame rotations.

Atmosphere reference: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562, NASA-TM-X-74335),
Table I (SI units, by geometric altitude Z): temperature, pressure, density and speed of
sound as printed there. Up to 32 km the 1976 standard equals the
ICAO standard atmosphere.

Frames reference: Stevens & Lewis, *Aircraft Control and Simulation*, 3rd ed., section 1.3
(3-2-1 Cardan angles; the DCM is the product of three plane rotations) and section 2.3
(alpha = atan2(w, u), beta = asin(v / V)); the Euler-rate kinematics follow from the DCM
kinematics dC/dt = -[omega x] C, checked here by finite differences.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from terminal_sim_ros.core.atmosphere import atmosphere
from terminal_sim_ros.core.frames import (
    air_angles,
    dcm_body_from_rwy,
    dcm_body_from_wind,
    dcm_rwy_from_body,
    euler_from_dcm_body_from_rwy,
    euler_rates_from_body_rates,
)

# USSA-1976 Table I, geometric altitude (m): T (K), p (Pa), rho (kg/m^3), a (m/s), as printed
# (T to 1 mK, p and rho to 5 significant figures, a to 0.01 m/s).
USSA_1976_TABLE_I = [
    (0.0, 288.150, 1.01325e5, 1.2250, 340.29),
    (1000.0, 281.651, 8.9876e4, 1.1117, 336.43),
    (5000.0, 255.676, 5.4048e4, 7.3643e-1, 320.55),
    (11000.0, 216.774, 2.2700e4, 3.6480e-1, 295.15),
    (20000.0, 216.650, 5.5293e3, 8.8910e-2, 295.07),
    (32000.0, 228.490, 8.8906e2, 1.3555e-2, 303.02),
]


@pytest.mark.parametrize(('z_m', 't_k', 'p_pa', 'rho', 'a_mps'), USSA_1976_TABLE_I)
def test_atmosphere_matches_the_ussa_1976_table(z_m: float, t_k: float, p_pa: float,
                                                rho: float, a_mps: float) -> None:
    """T, p, rho and a at the table altitudes, to the printed precision."""
    s = atmosphere(z_m)
    # one unit of the last printed digit (1e-4 relative at 5 significant figures)
    assert s.temperature_k == pytest.approx(t_k, abs=1.0e-3)
    assert s.pressure_pa == pytest.approx(p_pa, rel=1.0e-4)
    assert s.density_kgpm3 == pytest.approx(rho, rel=1.0e-4)
    assert s.speed_of_sound_mps == pytest.approx(a_mps, abs=1.0e-2)


def test_off_standard_day_shifts_temperature_at_the_same_pressure() -> None:
    """ISA+15: T + 15 K, the standard pressure, and rho from the gas law (R = R*/M0)."""
    r_air = 8314.32 / 28.9644        # USSA-1976 R* and M0
    for z in (0.0, 1500.0):
        std = atmosphere(z)
        hot = atmosphere(z, 15.0)
        assert hot.temperature_k == pytest.approx(std.temperature_k + 15.0, abs=1e-9)
        assert hot.pressure_pa == pytest.approx(std.pressure_pa, rel=1e-12)
        assert hot.density_kgpm3 == pytest.approx(
            hot.pressure_pa / (r_air * hot.temperature_k), rel=1e-9)
        assert hot.speed_of_sound_mps == pytest.approx(
            math.sqrt(1.4 * r_air * hot.temperature_k), rel=1e-9)


# --- frames ------------------------------------------------------------------------------

def _rot1(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _rot2(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _rot3(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


@pytest.fixture(scope='module')
def random_angles() -> np.ndarray:
    """phi, psi in (-pi, pi), theta in (-89, 89) deg."""
    rng = np.random.default_rng(20261214)
    n = 200
    return np.column_stack((rng.uniform(-math.pi, math.pi, n),
                            rng.uniform(-math.radians(89.0), math.radians(89.0), n),
                            rng.uniform(-math.pi, math.pi, n)))


def test_dcm_is_the_product_of_the_three_plane_rotations(random_angles: np.ndarray) -> None:
    """body_from_rwy = R1(phi) R2(theta) R3(psi), orthonormal with determinant +1."""
    for phi, theta, psi in random_angles:
        m = dcm_body_from_rwy(phi, theta, psi)
        ref = _rot1(phi) @ _rot2(theta) @ _rot3(psi)
        np.testing.assert_allclose(m, ref, atol=1e-14)
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-13)


def test_dcm_known_attitudes() -> None:
    """Heading 90 deg: runway y (right) is body x. Pitch up: gravity has a -x component."""
    m = dcm_body_from_rwy(0.0, 0.0, math.pi / 2.0)
    np.testing.assert_allclose(m @ np.array([0.0, 1.0, 0.0]), [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(m @ np.array([1.0, 0.0, 0.0]), [0.0, -1.0, 0.0], atol=1e-15)
    th = math.radians(10.0)
    np.testing.assert_allclose(dcm_body_from_rwy(0.0, th, 0.0) @ np.array([0.0, 0.0, 1.0]),
                               [-math.sin(th), 0.0, math.cos(th)], atol=1e-15)
    ph = math.radians(30.0)   # right wing down: gravity gets a +y (right) body component
    np.testing.assert_allclose(dcm_body_from_rwy(ph, 0.0, 0.0) @ np.array([0.0, 0.0, 1.0]),
                               [0.0, math.sin(ph), math.cos(ph)], atol=1e-15)


def test_body_rwy_round_trip(random_angles: np.ndarray) -> None:
    """v_body -> v_rwy -> v_body returns the vector, and rwy_from_body is the transpose."""
    rng = np.random.default_rng(7)
    for phi, theta, psi in random_angles:
        v_body = rng.normal(size=3) * 30.0
        to_rwy = dcm_rwy_from_body(phi, theta, psi)
        to_body = dcm_body_from_rwy(phi, theta, psi)
        np.testing.assert_allclose(to_rwy, to_body.T, atol=1e-15)
        v_rwy = to_rwy @ v_body
        assert np.linalg.norm(v_rwy) == pytest.approx(np.linalg.norm(v_body), rel=1e-13)
        np.testing.assert_allclose(to_body @ v_rwy, v_body, atol=1e-12)


def test_euler_from_dcm_inverts_the_dcm(random_angles: np.ndarray) -> None:
    """The Euler angles recovered from the DCM are the ones it was built from."""
    for phi, theta, psi in random_angles:
        got = euler_from_dcm_body_from_rwy(dcm_body_from_rwy(phi, theta, psi))
        np.testing.assert_allclose(got, (phi, theta, psi), atol=1e-10)


@pytest.mark.parametrize(('uvw', 'expected'), [
    ((10.0, 0.0, 10.0), (math.sqrt(200.0), math.pi / 4.0, 0.0)),
    ((30.0, -10.0, 0.0), (math.sqrt(1000.0), 0.0, math.asin(-10.0 / math.sqrt(1000.0)))),
    ((0.0, 5.0, 0.0), (5.0, 0.0, math.pi / 2.0)),
    ((-20.0, 0.0, 0.0), (20.0, math.pi, 0.0)),
    ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
])
def test_air_angles_known_vectors(uvw: tuple[float, float, float],
                                  expected: tuple[float, float, float]) -> None:
    """alpha = atan2(w, u), beta = asin(v/V): air from the left (v < 0) is negative beta."""
    np.testing.assert_allclose(air_angles(*uvw), expected, atol=1e-12)


def test_air_angles_round_trip_through_the_wind_axes() -> None:
    """V (cos a cos b, sin b, sin a cos b) gives back V, a, b; wind x maps onto it."""
    rng = np.random.default_rng(3)
    for _ in range(100):
        vt = rng.uniform(5.0, 80.0)
        a = rng.uniform(-0.6, 0.6)
        b = rng.uniform(-0.6, 0.6)
        u = vt * math.cos(a) * math.cos(b)
        v = vt * math.sin(b)
        w = vt * math.sin(a) * math.cos(b)
        np.testing.assert_allclose(air_angles(u, v, w), (vt, a, b), atol=1e-12)
        np.testing.assert_allclose(dcm_body_from_wind(a, b) @ np.array([vt, 0.0, 0.0]),
                                   (u, v, w), atol=1e-12)


def test_euler_rates_known_cases() -> None:
    """Level: rates equal p, q, r. Rolled 90 deg: theta-dot = -r, psi-dot = q."""
    np.testing.assert_allclose(euler_rates_from_body_rates(0.0, 0.0, 0.1, 0.2, 0.3),
                               (0.1, 0.2, 0.3), atol=1e-15)
    np.testing.assert_allclose(euler_rates_from_body_rates(math.pi / 2.0, 0.0, 0.1, 0.2, 0.3),
                               (0.1, -0.3, 0.2), atol=1e-15)
    # pitched 30 deg, pure body yaw rate r: psi-dot = r / cos(theta), phi-dot = r tan(theta)
    th = math.radians(30.0)
    np.testing.assert_allclose(euler_rates_from_body_rates(0.0, th, 0.0, 0.0, 0.3),
                               (0.3 * math.tan(th), 0.0, 0.3 / math.cos(th)), atol=1e-15)


def test_euler_rates_agree_with_the_dcm_kinematics(random_angles: np.ndarray) -> None:
    """d/dt C(euler) along the Euler rates equals -[omega x] C (central differences)."""
    rng = np.random.default_rng(11)
    h = 1e-6
    for phi, theta, psi in random_angles[:50]:
        p, q, r = rng.normal(size=3)
        rates = np.array(euler_rates_from_body_rates(phi, theta, p, q, r))
        e = np.array([phi, theta, psi])
        c_plus = dcm_body_from_rwy(*(e + h * rates))
        c_minus = dcm_body_from_rwy(*(e - h * rates))
        cdot = (c_plus - c_minus) / (2.0 * h)
        omega_x = np.array([[0.0, -r, q], [r, 0.0, -p], [-q, p, 0.0]])
        scale = 1.0 / max(math.cos(theta), 1e-3)   # the rates grow like 1/cos(theta)
        np.testing.assert_allclose(cdot, -omega_x @ dcm_body_from_rwy(phi, theta, psi),
                                   atol=1e-6 * scale)

"""Frame flips between the core and ROS (REP 103): every conversion round-trips, and the
attitude quaternion matches independent constructions.

References: REP 103 (runway x along, y left, z up; base_link FLU); the core's frames
(core/frames.py: rwy NED-like, body FRD, 3-2-1 Cardan angles, Stevens & Lewis 1.3). The
quaternion is checked against the core's own DCM flipped as matrices (F R F), against
scipy's rotation from that matrix and from its own Euler sequence, and by the physical
meaning of pitch, roll and heading.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from terminal_sim_ros.core.frames import dcm_rwy_from_body
from terminal_sim_ros.core.units import G0_MPS2
from terminal_sim_ros.interface import frames as C
from terminal_sim_ros.interface import stamps as S

F = np.diag([1.0, -1.0, -1.0])
RNG = np.random.default_rng(20240611)


def random_angles(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    phi = RNG.uniform(-math.pi, math.pi, n)
    theta = RNG.uniform(-1.5, 1.5, n)            # away from the +-90 deg singularity
    psi = RNG.uniform(-math.pi, math.pi, n)
    return phi, theta, psi


@pytest.mark.parametrize('forward, back', [
    (C.runway_from_rwy, C.rwy_from_runway),
    (C.rwy_from_runway, C.runway_from_rwy),
    (C.flu_from_frd, C.frd_from_flu),
    (C.frd_from_flu, C.flu_from_frd),
    (C.specific_force_flu_mps2, C.load_factor_body),
    (C.load_factor_body, C.specific_force_flu_mps2),
])
def test_vector_conversions_round_trip(forward, back) -> None:
    v = RNG.normal(size=(50, 3)) * 30.0
    np.testing.assert_allclose(back(forward(v)), v, rtol=0, atol=1e-12)
    one = np.array([1.5, -2.0, 3.0])
    np.testing.assert_allclose(back(forward(one)), one, rtol=0, atol=1e-15)


def test_vector_flips_follow_rep_103() -> None:
    # core y right, z down -> ROS y left, z up; x (forward, along the runway) unchanged
    np.testing.assert_array_equal(C.runway_from_rwy([10.0, 2.0, -30.0]), [10.0, -2.0, 30.0])
    np.testing.assert_array_equal(C.flu_from_frd([30.0, 1.0, 2.0]), [30.0, -1.0, -2.0])


def test_level_flight_specific_force_reads_plus_g_up() -> None:
    f = C.specific_force_flu_mps2([0.0, 0.0, 1.0])           # the core's n = 1 level
    np.testing.assert_allclose(f, [0.0, 0.0, G0_MPS2], atol=1e-12)


def test_wrong_shapes_are_rejected() -> None:
    with pytest.raises(ValueError, match='3 components'):
        C.runway_from_rwy([1.0, 2.0])
    with pytest.raises(ValueError, match='quaternions'):
        C.euler_rwy_from_quaternion([0.0, 0.0, 1.0])


def test_euler_quaternion_round_trip() -> None:
    phi, theta, psi = random_angles(500)
    q = C.quaternion_runway_from_base_link(phi, theta, psi)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14)
    back = C.euler_rwy_from_quaternion(q)
    for got, want in zip(back, (phi, theta, psi), strict=True):
        np.testing.assert_allclose(np.angle(np.exp(1j * (got - want))), 0.0, atol=1e-9)
    # a scaled quaternion gives the same angles
    back2 = C.euler_rwy_from_quaternion(3.0 * q)
    np.testing.assert_allclose(np.array(back2), np.array(back), atol=1e-12)


def test_quaternion_matches_the_core_dcm_flipped() -> None:
    phi, theta, psi = random_angles(200)
    q = C.quaternion_runway_from_base_link(phi, theta, psi)
    r_ros = C.dcm_from_quaternion(q)
    for k in range(len(phi)):
        r_core = dcm_rwy_from_body(phi[k], theta[k], psi[k])
        want = F @ r_core @ F                  # runway <- rwy <- body <- base_link
        np.testing.assert_allclose(r_ros[k], want, atol=1e-12,
                                   err_msg=f'phi {phi[k]}, theta {theta[k]}, psi {psi[k]}')


def test_quaternion_matches_scipy() -> None:
    phi, theta, psi = random_angles(200)
    q = C.quaternion_runway_from_base_link(phi, theta, psi)
    # scipy's intrinsic Z-Y-X (yaw, pitch, roll) rotation, flipped as matrices
    r_core = Rotation.from_euler('ZYX', np.stack([psi, theta, phi], axis=1)).as_matrix()
    q_scipy = Rotation.from_matrix(F @ r_core @ F).as_quat()       # (x, y, z, w)
    sign = np.sign(np.sum(q * q_scipy, axis=1))[:, None]
    np.testing.assert_allclose(q, sign * q_scipy, atol=1e-12)
    # and in ROS terms the same attitude is roll phi, pitch -theta, yaw -psi
    q_ros = Rotation.from_euler('ZYX', np.stack([-psi, -theta, phi], axis=1)).as_quat()
    sign = np.sign(np.sum(q * q_ros, axis=1))[:, None]
    np.testing.assert_allclose(q, sign * q_ros, atol=1e-12)


def test_attitude_signs_mean_what_pilots_mean() -> None:
    deg = math.pi / 180.0
    # nose up 10 deg: the nose (base_link x) points up in runway (z up)
    r = C.dcm_from_quaternion(C.quaternion_runway_from_base_link(0.0, 10 * deg, 0.0))
    assert r[2, 0] == pytest.approx(math.sin(10 * deg))
    # heading 30 deg to the right of the runway: the nose points to -y (y is left)
    r = C.dcm_from_quaternion(C.quaternion_runway_from_base_link(0.0, 0.0, 30 * deg))
    assert r[1, 0] == pytest.approx(-math.sin(30 * deg))
    # right wing down 20 deg: the left wing (base_link y) rises
    r = C.dcm_from_quaternion(C.quaternion_runway_from_base_link(20 * deg, 0.0, 0.0))
    assert r[2, 1] == pytest.approx(math.sin(20 * deg))


def test_core_quaternion_rotates_like_the_core_dcm() -> None:
    phi, theta, psi = random_angles(50)
    q = C.quaternion_rwy_from_body(phi, theta, psi)
    r = C.dcm_from_quaternion(q)
    for k in range(len(phi)):
        np.testing.assert_allclose(r[k], dcm_rwy_from_body(phi[k], theta[k], psi[k]),
                                   atol=1e-12)


def test_time_conversions_round_trip() -> None:
    ns = np.array([0, 1, 999_999_999, 1_000_000_000, 5_000_000_000_123, -1, -1_500_000_000],
                  dtype=np.int64)
    sec, nsec = S.sec_nanosec(ns)
    assert np.all((nsec >= 0) & (nsec < 1_000_000_000))
    np.testing.assert_array_equal(S.ns_from_sec_nanosec(sec, nsec), ns)
    t = np.arange(0, 12001) * 0.005
    np.testing.assert_array_equal(S.stamp_ns(S.time_s(S.stamp_ns(t))), S.stamp_ns(t))
    assert S.stamp_ns(0.005 * 3) == 15_000_000
    with pytest.raises(ValueError, match='int32'):
        S.sec_nanosec(np.array([2**62]))


def test_base_link_vectors_rotate_into_runway_as_the_core_rotates_into_rwy() -> None:
    phi, theta, psi = random_angles(40)
    v_body = RNG.normal(size=(40, 3)) * 30.0
    q = C.quaternion_runway_from_base_link(phi, theta, psi) * 3.0     # not unit: normalised
    got = C.rwy_from_runway(C.runway_vector_from_base_link(q, C.flu_from_frd(v_body)))
    for k in range(len(phi)):
        np.testing.assert_allclose(got[k], dcm_rwy_from_body(phi[k], theta[k], psi[k])
                                   @ v_body[k], rtol=0, atol=1e-12)

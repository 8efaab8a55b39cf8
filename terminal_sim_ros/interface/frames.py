"""The one place where frames flip between the core and ROS (REP 103).

Core frames (design.md section 3): ``rwy`` = runway frame, x along the landing direction,
y right, z down; ``body`` = FRD at the CG. ROS frames: world ``runway`` = x along the
runway, y left, z up; body ``base_link`` = x forward, y left, z up (FLU), origin at the CG.

Both flips are the same proper rotation, 180 deg about x: ``F = diag(1, -1, -1)``, so

- a vector or point: ``v_runway = F v_rwy``, ``v_flu = F v_frd`` (and back, ``F`` is its
  own inverse);
- the attitude: ``R_runway_from_base_link = F R_rwy_from_body F``; for the quaternion
  (Hamilton, scalar ``w``) conjugation by the x half-turn keeps ``w`` and ``x`` and negates
  ``y`` and ``z``. So ROS roll = phi, pitch = -theta, yaw = -psi;
- the load factor: the core's ``n_body`` is the specific force over g0 with the sign
  flipped (n = (0, 0, 1) in level flight); ROS publishes the specific force itself in
  ``base_link`` (what an IMU reads: +9.81 m/s^2 on z in level flight):
  ``f_flu = -g0 F n_body``.

Every function takes one value or arrays of many (the last axis holds x, y, z); none needs
rclpy. The live nodes, the bag writer and the bag reader all flip through these functions
(stamps are in :mod:`terminal_sim_ros.interface.stamps`).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core.units import G0_MPS2

Arr = npt.NDArray[np.float64]

FRAME_RUNWAY = 'runway'
FRAME_BASE_LINK = 'base_link'

_FLIP = np.array([1.0, -1.0, -1.0])


def _flip(v: npt.ArrayLike) -> Arr:
    a = np.asarray(v, dtype=np.float64)
    if a.shape[-1:] != (3,):
        raise ValueError(f'expected 3 components on the last axis, got shape {a.shape}')
    return a * _FLIP


# --- vectors and points ---------------------------------------------------------------------
def runway_from_rwy(v_rwy: npt.ArrayLike) -> Arr:
    """A point or vector in the core runway frame (y right, z down) -> ROS ``runway``."""
    return _flip(v_rwy)


def rwy_from_runway(v_runway: npt.ArrayLike) -> Arr:
    """A point or vector in ROS ``runway`` (y left, z up) -> the core runway frame."""
    return _flip(v_runway)


def flu_from_frd(v_frd: npt.ArrayLike) -> Arr:
    """A body vector, FRD (core ``body``) -> FLU (ROS ``base_link``)."""
    return _flip(v_frd)


def frd_from_flu(v_flu: npt.ArrayLike) -> Arr:
    """A body vector, FLU (ROS ``base_link``) -> FRD (core ``body``)."""
    return _flip(v_flu)


# --- attitude -------------------------------------------------------------------------------
def quaternion_rwy_from_body(phi_rad: npt.ArrayLike, theta_rad: npt.ArrayLike,
                             psi_rad: npt.ArrayLike) -> Arr:
    """Core attitude quaternion (x, y, z, w) of the 3-2-1 angles, body FRD -> rwy.

    Stevens & Lewis, 3rd ed., eq. 1.8-18: the product of the yaw, pitch and roll
    half-angle quaternions; ``v_rwy = q v_body q*``.
    """
    hp = 0.5 * np.asarray(phi_rad, dtype=np.float64)
    ht = 0.5 * np.asarray(theta_rad, dtype=np.float64)
    hs = 0.5 * np.asarray(psi_rad, dtype=np.float64)
    cp, sp = np.cos(hp), np.sin(hp)
    ct, st = np.cos(ht), np.sin(ht)
    cs, ss = np.cos(hs), np.sin(hs)
    w = cp * ct * cs + sp * st * ss
    x = sp * ct * cs - cp * st * ss
    y = cp * st * cs + sp * ct * ss
    z = cp * ct * ss - sp * st * cs
    return np.stack([x, y, z, w], axis=-1)


def quaternion_runway_from_base_link(phi_rad: npt.ArrayLike, theta_rad: npt.ArrayLike,
                                     psi_rad: npt.ArrayLike) -> Arr:
    """ROS orientation (x, y, z, w) of ``base_link`` in ``runway`` from the core's angles.

    Args:
        phi_rad, theta_rad, psi_rad: the core's 3-2-1 roll, pitch and heading (relative to
            the runway axis), rwy -> body FRD.
    """
    q = quaternion_rwy_from_body(phi_rad, theta_rad, psi_rad)
    return q * np.array([1.0, -1.0, -1.0, 1.0])


def euler_rwy_from_quaternion(q_runway_from_base_link: npt.ArrayLike
                              ) -> tuple[Arr, Arr, Arr]:
    """The core's (phi, theta, psi) from a ROS ``base_link`` orientation in ``runway``.

    The inverse of :func:`quaternion_runway_from_base_link` (the quaternion is normalised
    first; theta within +-90 deg, phi and psi within +-180 deg).
    """
    q = np.asarray(q_runway_from_base_link, dtype=np.float64)
    if q.shape[-1:] != (4,):
        raise ValueError(f'expected quaternions (x, y, z, w) on the last axis, got {q.shape}')
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], -q[..., 1], -q[..., 2], q[..., 3]    # back to rwy <- body
    phi = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    theta = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    psi = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return phi, theta, psi


def dcm_from_quaternion(q: npt.ArrayLike) -> Arr:
    """Rotation matrix of a unit quaternion (x, y, z, w): ``v_parent = R @ v_child``."""
    a = np.asarray(q, dtype=np.float64)
    x, y, z, w = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    r = np.empty(a.shape[:-1] + (3, 3))
    r[..., 0, 0] = 1 - 2 * (y * y + z * z)
    r[..., 0, 1] = 2 * (x * y - z * w)
    r[..., 0, 2] = 2 * (x * z + y * w)
    r[..., 1, 0] = 2 * (x * y + z * w)
    r[..., 1, 1] = 1 - 2 * (x * x + z * z)
    r[..., 1, 2] = 2 * (y * z - x * w)
    r[..., 2, 0] = 2 * (x * z - y * w)
    r[..., 2, 1] = 2 * (y * z + x * w)
    r[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return r


# --- accelerations --------------------------------------------------------------------------
def specific_force_flu_mps2(load_factor_body: npt.ArrayLike) -> Arr:
    """Specific force in ``base_link`` (m/s^2, IMU convention) from the core's load factor."""
    return -G0_MPS2 * _flip(load_factor_body)


def load_factor_body(specific_force_flu_mps2: npt.ArrayLike) -> Arr:
    """The core's load factor (body FRD, n_z = 1 in level flight) from the specific force."""
    return np.asarray(-_flip(specific_force_flu_mps2) / G0_MPS2, dtype=np.float64)


def runway_vector_from_base_link(q_runway_from_base_link: npt.ArrayLike,
                                 v_base_link: npt.ArrayLike) -> Arr:
    """A ``base_link`` vector expressed in ``runway``, ``v_runway = R(q) v_base_link``.

    Args:
        q_runway_from_base_link: orientations (x, y, z, w), (..., 4); normalised here.
        v_base_link: vectors in ``base_link`` (FLU), (..., 3).
    """
    q = np.asarray(q_runway_from_base_link, dtype=np.float64)
    r = dcm_from_quaternion(q / np.linalg.norm(q, axis=-1, keepdims=True))
    return np.einsum('...ij,...j->...i', r, np.asarray(v_base_link, dtype=np.float64))

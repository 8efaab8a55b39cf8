"""Simulation time on the wire: integer-nanosecond stamps and the step they name.

ROS stamps are integer nanoseconds of simulation time, split into ``sec``/``nanosec`` as
builtin_interfaces/Time does. The offline loop's clock is ``t = k dt``
(:func:`terminal_sim_ros.session.loop.run_periods`) and a stamp is that time rounded to the
nanosecond, so a stamp on the step grid gives back the float the core's clock holds.
Plain numpy; every function takes one value or arrays of many.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

Arr = npt.NDArray[np.float64]
IArr = npt.NDArray[np.int64]

NS_PER_S = 1_000_000_000


def stamp_ns(time_s: npt.ArrayLike) -> IArr:
    """Simulation time in s -> integer nanoseconds (rounded to the nearest)."""
    return np.rint(np.asarray(time_s, dtype=np.float64) * 1e9).astype(np.int64)


def time_s(stamp: npt.ArrayLike) -> Arr:
    """Integer nanoseconds -> seconds."""
    return np.asarray(stamp, dtype=np.int64).astype(np.float64) * 1e-9


def sec_nanosec(stamp: npt.ArrayLike) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.uint32]]:
    """builtin_interfaces/Time fields of nanosecond stamps (``nanosec`` in [0, 1e9))."""
    ns = np.asarray(stamp, dtype=np.int64)
    sec, nsec = np.divmod(ns, NS_PER_S)
    if np.any((sec < np.iinfo(np.int32).min) | (sec > np.iinfo(np.int32).max)):
        raise ValueError('a stamp is outside the int32 seconds of builtin_interfaces/Time')
    return sec.astype(np.int32), nsec.astype(np.uint32)


def ns_from_sec_nanosec(sec: npt.ArrayLike, nanosec: npt.ArrayLike) -> IArr:
    """Nanosecond stamps from builtin_interfaces/Time fields."""
    return np.asarray(sec, dtype=np.int64) * NS_PER_S + np.asarray(nanosec, dtype=np.int64)


def header_stamp_ns(header: Any) -> int:
    """The stamp of a std_msgs/Header (or any object with ``stamp.sec/nanosec``) in ns."""
    return int(header.stamp.sec) * NS_PER_S + int(header.stamp.nanosec)


def step_index(stamp: int, dt_s: float) -> int | None:
    """The step ``k`` whose time ``k dt_s``, rounded to ns, is ``stamp``; else ``None``."""
    k = int(round(stamp * 1e-9 / dt_s))
    if k >= 0 and int(stamp_ns(k * dt_s)) == stamp:
        return k
    return None


def sim_time_s(stamp: int, dt_s: float) -> float:
    """The simulation time a stamp names, as the core's clock holds it.

    The pilot compares time differences with thresholds (e.g. one second after touchdown),
    so the same float matters: a stamp on the step grid gives ``k dt``; any other stamp its
    value in seconds.
    """
    k = step_index(stamp, dt_s)
    return k * dt_s if k is not None else stamp * 1e-9


def time_step_s(stamp: int, previous: int, dt_s: float) -> float:
    """Time between two stamps as the offline loop computes it (``n dt`` on the grid)."""
    k = step_index(stamp, dt_s)
    k0 = step_index(previous, dt_s)
    if k is not None and k0 is not None:
        return dt_s * (k - k0)
    return (stamp - previous) * 1e-9

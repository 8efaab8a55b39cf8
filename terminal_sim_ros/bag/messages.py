"""The contract's messages built from the simulation's rows, serialized to CDR.

A row is what the core records per step: time, continuous state ``x``, actuator positions
``act``, outputs ``y``, environment ``env`` (and the held commands ``cmd``), all at the
start of the step (:class:`terminal_sim_ros.core.simulation.History`). The offline runner
passes a whole run's rows; a live node can pass its one current row and publish the bytes
(``Publisher.publish(bytes)``), so both emit identical messages.

What each topic carries (core frames flipped only through
:mod:`terminal_sim_ros.nodes.conversions`):

- ``/clock``: the row's time;
- ``/aircraft/odom``: CG position and attitude of ``base_link`` in ``runway``; linear
  velocity w.r.t. the ground and angular rate in ``base_link``; covariances zero (exact);
- ``/aircraft/airspeed``: velocity w.r.t. the air mass in ``base_link``;
- ``/aircraft/accel``: specific force (m/s^2, what an accelerometer reads; load factor
  times g0) and angular acceleration (rad/s^2), ``base_link``;
- ``/aircraft/surfaces``, ``/controls/command``: positions, resp. commands, in SI (rad;
  throttle and brakes 0..1) with the core's sign conventions
  (:class:`terminal_sim_ros.core.simulation.Commands`);
- ``/gear/struts``: per leg stroke (m), stroke rate (m/s), axial strut force (N);
- ``/gear/<leg>/wrench``: ground force on the tire and its moment about the CG, in
  ``base_link`` (N, N m);
- ``/aircraft/clearance/<point>``: height of the structure point above the runway (m,
  negative while it penetrates in a strike), float32;
- ``/wind/velocity``: air-mass velocity at the CG in ``runway``;
- ``/wind/angular_rate``: the turbulence's angular gust rates (p, q, r of the air mass,
  rad/s) on the axes of ``runway``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.bag import topics as T
from terminal_sim_ros.bag.cdr import FixedLayout
from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.msgdefs import typestore
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.nodes import conversions as C

if TYPE_CHECKING:
    from terminal_sim_ros.core.simulation import History, Simulation

Arr = npt.NDArray[np.float64]
Fields = dict[str, npt.NDArray[np.generic]]


@dataclass(frozen=True)
class Rows:
    """Simulation rows: ``n`` instants of time, state, actuators, outputs, environment.

    ``cmd`` (n, 8) holds the commands in force at each instant, when known.
    """

    time_s: Arr
    x: Arr
    act: Arr
    y: Arr
    env: Arr
    cmd: Arr | None = None

    def __post_init__(self) -> None:
        n = len(self.time_s)
        for name in ('x', 'act', 'y', 'env') + (('cmd',) if self.cmd is not None else ()):
            a = getattr(self, name)
            if a.ndim != 2 or a.shape[0] != n:
                raise BagError(f'rows: {name} must have {n} rows, has shape {a.shape}')
        bad_cmd = self.cmd is not None and self.cmd.shape[1] != L.N_ACT
        if self.act.shape[1] != L.N_ACT or bad_cmd:
            raise BagError(f'rows: actuators and commands need {L.N_ACT} columns')

    @property
    def n(self) -> int:
        """Number of instants."""
        return len(self.time_s)

    @staticmethod
    def from_history(h: History, cmd: npt.ArrayLike | None = None) -> Rows:
        """The rows of a compiled run; ``cmd`` one row of commands or one per instant."""
        c = None
        if cmd is not None:
            c = np.broadcast_to(np.asarray(cmd, dtype=np.float64), h.act.shape)
        return Rows(h.time_s, h.x, h.act, h.y, h.env, c)

    def every(self, n: int) -> Rows:
        """Every ``n``-th row from the first (one a control period, as a live graph sends)."""
        if n <= 1:
            return self
        c = None if self.cmd is None else self.cmd[::n]
        return Rows(self.time_s[::n], self.x[::n], self.act[::n], self.y[::n], self.env[::n],
                    c)

    @staticmethod
    def from_simulation(sim: Simulation, y: Arr | None = None) -> Rows:
        """The one current row of a stepping :class:`Simulation` (what a live node sends).

        ``y``: the outputs to send (default ``sim.y``, evaluated where the last step left
        them; the dynamics node passes the outputs evaluated at the current state).
        """
        out = sim.y if y is None else y
        return Rows(np.array([sim.time_s]), sim.x[None, :].copy(), sim.act[None, :].copy(),
                    out[None, :].copy(), sim.env[None, :].copy(), sim.cmd[None, :].copy())


def _stamp(stamp: tuple[npt.NDArray[np.int32], npt.NDArray[np.uint32]],
           prefix: str = 'header.stamp') -> Fields:
    sec, nsec = stamp
    return {f'{prefix}.sec': sec, f'{prefix}.nanosec': nsec}


def _cross(a: Arr, b: Arr) -> Arr:
    """Row-wise cross product of (n, 3) arrays (np.cross costs ~20 us a call on one row)."""
    out = np.empty_like(b)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _xyz(prefix: str, v: Arr) -> Fields:
    return {f'{prefix}.x': v[:, 0], f'{prefix}.y': v[:, 1], f'{prefix}.z': v[:, 2]}


def leg_moment_arms_m(params: Arr, rows: Rows, n_legs: int) -> Arr:
    """Tire points relative to the CG in body FRD axes, (n, n_legs, 3).

    The leg geometry of the packed parameters (attachment minus CG offset) moved along the
    strut axis by the stroke, as the model places the tire (core/model.py).
    """
    cg = params[L.P_CG_OFFSET_M:L.P_CG_OFFSET_M + 3]
    out = np.empty((rows.n, n_legs, 3))
    for i in range(n_legs):
        o = L.P_LEG0 + L.NP_LEG * i
        attach = params[o + L.LP_ATTACH_M:o + L.LP_ATTACH_M + 3]
        axis = params[o + L.LP_AXIS:o + L.LP_AXIS + 3]
        s = rows.y[:, L.Y_LEG0 + L.NY_LEG * i + L.YL_STROKE_M]
        out[:, i, :] = attach - cg + s[:, None] * axis
    return out


def topic_fields(rows: Rows, params: Arr, leg_names: tuple[str, ...],
                 point_names: tuple[str, ...]) -> dict[str, Fields]:
    """The numeric fields of every regular topic, one array entry per row.

    Args:
        rows: the instants to publish.
        params: the packed model parameters (``Simulation.p``), for the leg geometry.
        leg_names, point_names: as the simulation names them.
    """
    x, y = rows.x, rows.y
    out: dict[str, Fields] = {}
    # one conversion for every topic: all messages of an instant carry the same stamp
    stamp = C.sec_nanosec(C.stamp_ns(rows.time_s))
    out[T.CLOCK] = _stamp(stamp, 'clock')
    q = C.quaternion_runway_from_base_link(x[:, L.X_EULER_RAD], x[:, L.X_EULER_RAD + 1],
                                           x[:, L.X_EULER_RAD + 2])
    odom = _stamp(stamp)
    odom |= _xyz('pose.pose.position', C.runway_from_rwy(x[:, L.X_P_RWY_M:L.X_P_RWY_M + 3]))
    odom |= {'pose.pose.orientation.x': q[:, 0], 'pose.pose.orientation.y': q[:, 1],
             'pose.pose.orientation.z': q[:, 2], 'pose.pose.orientation.w': q[:, 3]}
    odom |= _xyz('twist.twist.linear',
                 C.flu_from_frd(x[:, L.X_V_BODY_MPS:L.X_V_BODY_MPS + 3]))
    odom |= _xyz('twist.twist.angular',
                 C.flu_from_frd(x[:, L.X_OMEGA_BODY_RADPS:L.X_OMEGA_BODY_RADPS + 3]))
    out[T.ODOM] = odom
    out[T.AIRSPEED] = _stamp(stamp) | _xyz(
        'vector', C.flu_from_frd(y[:, L.Y_V_AIR_BODY_MPS:L.Y_V_AIR_BODY_MPS + 3]))
    out[T.ACCEL] = (_stamp(stamp)
                    | _xyz('accel.linear', C.specific_force_flu_mps2(
                        y[:, L.Y_LOAD_FACTOR:L.Y_LOAD_FACTOR + 3]))
                    | _xyz('accel.angular',
                           C.flu_from_frd(y[:, L.Y_OMEGA_DOT:L.Y_OMEGA_DOT + 3])))
    out[T.SURFACES] = _stamp(stamp) | {'position': rows.act}
    n_legs = len(leg_names)
    leg = np.stack([y[:, L.Y_LEG0 + L.NY_LEG * i:L.Y_LEG0 + L.NY_LEG * (i + 1)]
                    for i in range(n_legs)], axis=1)                  # (n, legs, NY_LEG)
    out[T.STRUTS] = _stamp(stamp) | {'position': leg[:, :, L.YL_STROKE_M],
                                    'velocity': leg[:, :, L.YL_STROKE_RATE_MPS],
                                    'effort': leg[:, :, L.YL_STRUT_FORCE_N]}
    arms = leg_moment_arms_m(params, rows, n_legs)
    for i, name in enumerate(leg_names):
        f_frd = leg[:, i, L.YL_FORCE_BODY_N:L.YL_FORCE_BODY_N + 3]
        m_frd = _cross(arms[:, i, :], f_frd)
        out[T.wrench_topic(name)] = (_stamp(stamp) | _xyz('wrench.force', C.flu_from_frd(f_frd))
                                     | _xyz('wrench.torque', C.flu_from_frd(m_frd)))
    base = L.Y_LEG0 + L.NY_LEG * n_legs
    for j, name in enumerate(point_names):
        clearance = y[:, base + L.NY_POINT * j + L.YP_CLEARANCE_M]
        out[T.clearance_topic(name)] = _stamp(stamp) | {
            'range': clearance, 'min_range': np.full(rows.n, -np.inf),
            'max_range': np.full(rows.n, np.inf)}
    out[T.WIND] = _stamp(stamp) | _xyz(
        'vector', C.runway_from_rwy(rows.env[:, L.E_WIND_RWY_MPS:L.E_WIND_RWY_MPS + 3]))
    out[T.WIND_RATE] = _stamp(stamp) | _xyz(
        'vector', C.runway_from_rwy(rows.env[:, L.E_GUST_RATE_RADPS:L.E_GUST_RATE_RADPS + 3]))
    if rows.cmd is not None:
        out[T.COMMAND] = _stamp(stamp) | {'position': rows.cmd}
    return out


class MessageEncoder:
    """The fixed CDR layouts of one airplane's topics.

    Args:
        specs: the topics (from :func:`terminal_sim_ros.bag.topics.contract`).
        leg_names, point_names: the airplane's legs and structure points.
    """

    def __init__(self, specs: tuple[T.TopicSpec, ...], leg_names: tuple[str, ...],
                 point_names: tuple[str, ...]) -> None:
        store = typestore()
        self.specs = {s.name: s for s in specs}
        self.layouts: dict[str, FixedLayout] = {}
        joints: Mapping[str, tuple[str, ...]] = {T.SURFACES: L.ACTUATOR_NAMES,
                                                 T.COMMAND: L.ACTUATOR_NAMES,
                                                 T.STRUTS: leg_names}
        for s in specs:
            if s.msgtype == 'std_msgs/msg/String':
                continue                       # variable text: serialized one by one
            strings: dict[str, str | tuple[str, ...]] = {}
            lengths: dict[str, int] = {}
            if s.msgtype == 'nav_msgs/msg/Odometry':
                strings = {'header.frame_id': s.frame_id, 'child_frame_id': C.FRAME_BASE_LINK}
            elif s.msgtype == 'sensor_msgs/msg/JointState':
                names = joints[s.name]
                strings = {'header.frame_id': s.frame_id, 'name': names}
                lengths = {'position': len(names)}
                if s.name == T.STRUTS:
                    lengths |= {'velocity': len(names), 'effort': len(names)}
            elif s.msgtype != 'rosgraph_msgs/msg/Clock':
                strings = {'header.frame_id': s.frame_id}
            self.layouts[s.name] = FixedLayout(store, s.msgtype, strings=strings,
                                               lengths=lengths)

    def encode(self, topic: str, n: int, fields: Mapping[str, npt.ArrayLike]) -> list[bytes]:
        """``n`` serialized messages of ``topic``."""
        try:
            layout = self.layouts[topic]
        except KeyError:
            raise BagError(f'{topic}: no fixed layout (have {sorted(self.layouts)})') from None
        return layout.encode_messages(n, fields)


def string_message(text: str) -> bytes:
    """A serialized std_msgs/String, zero-padded to a multiple of 4 bytes as Fast DDS sends
    it (so a live and an offline bag hold the same bytes)."""
    store = typestore()
    msg = store.types['std_msgs/msg/String'](data=text)
    raw = bytes(store.serialize_cdr(msg, 'std_msgs/msg/String'))
    return raw + bytes(-len(raw) % 4)

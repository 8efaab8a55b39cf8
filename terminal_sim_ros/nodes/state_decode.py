"""What the core's pilot and wind models read, rebuilt from the messages of one instant.

The dynamics node publishes the state of every control period as standard messages
(:mod:`terminal_sim_ros.bag.messages` says what each topic carries); the wind and autoland
nodes turn them back into the arrays the compiled models take, so that
``wind_step(..., x, -x[2], y[AIRSPEED], dt, ...)`` and ``pilot_step(..., t, dt, x, y, act,
cmd)`` (:func:`terminal_sim_ros.runner.run_loop`) see the numbers the offline loop sees. No
rclpy here: every decoder reads its message by attribute (``msg.pose.pose.position.x``), so
rclpy messages and rosbags' deserialized ones work alike, and the tests run without DDS.

What is rebuilt, and how (formulas as in :func:`terminal_sim_ros.core.model.derivatives`):

- the rigid state ``x[0:12]``: position, ground velocity, 3-2-1 angles and body rates from
  ``/aircraft/odom`` (frames flipped by :mod:`terminal_sim_ros.nodes.conversions`);
- air data from the air-relative velocity of ``/aircraft/airspeed``: airspeed
  ``V = sqrt(u^2 + w^2 + v^2)``, ``alpha = atan2(w, u)``, ``beta = asin(v / V)``,
  ``qbar = rho V^2 / 2`` and Mach with the 1976 atmosphere at the CG height of the odometry
  (runway elevation and ISA offset from the packed model parameters);
- the load factor and angular acceleration from ``/aircraft/accel``;
- actuator positions from ``/aircraft/surfaces`` (by joint name);
- per leg stroke, stroke rate and strut force from ``/gear/struts``, the ground force on
  the tire from ``/gear/<leg>/wrench``, and the contact flag (see :func:`leg_contact`).

Output entries that no message carries stay NaN, so nothing reads a silent zero. Every
decoder raises :class:`DecodeError` on a non-finite number, a wrong frame or a missing joint
name; the nodes count those as rejected inputs.

The second half of the module is the bookkeeping of the lockstep protocol, also ROS-free:
:class:`StampCollector` gathers the messages of one stamp until the set is complete and
recognises stale, repeated and reset stamps; :class:`Responder` is the protocol side of a
node that answers every complete set (rejections, the wait for subscribers before the first
answer, repeats, resets, counters and compute times for ``/diagnostics``);
:func:`sim_time_s` gives the simulation time a stamp names.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.atmosphere import isa
from terminal_sim_ros.core.frames import air_velocity
from terminal_sim_ros.core.model import air_data as model_air_data
from terminal_sim_ros.nodes import conversions as C

Arr = npt.NDArray[np.float64]
V = TypeVar('V')
A = TypeVar('A')

NS_PER_S = 1_000_000_000


class DecodeError(ValueError):
    """A message cannot be used: a non-finite number, a wrong frame, a missing name."""


# --- time ---------------------------------------------------------------------------------
def header_stamp_ns(header: Any) -> int:
    """The stamp of a std_msgs/Header (or any object with ``stamp.sec/nanosec``) in ns."""
    return int(header.stamp.sec) * NS_PER_S + int(header.stamp.nanosec)


def step_index(stamp_ns: int, dt_s: float) -> int | None:
    """The step ``k`` whose time ``k dt_s``, rounded to ns, is ``stamp_ns``; else ``None``."""
    k = int(round(stamp_ns * 1e-9 / dt_s))
    if k >= 0 and int(C.stamp_ns(k * dt_s)) == stamp_ns:
        return k
    return None


def sim_time_s(stamp_ns: int, dt_s: float) -> float:
    """The simulation time a stamp names, as the core's clock holds it.

    The offline loop's clock is ``t = k dt`` (runner.run_loop) and a stamp is that time
    rounded to the nanosecond. The pilot compares time differences with thresholds (e.g. one
    second after touchdown), so the same float matters: a stamp on the step grid gives
    ``k dt``; any other stamp its value in seconds.
    """
    k = step_index(stamp_ns, dt_s)
    return k * dt_s if k is not None else stamp_ns * 1e-9


def time_step_s(stamp_ns: int, previous_ns: int, dt_s: float) -> float:
    """Time between two stamps as the offline loop computes it (``n dt`` on the grid)."""
    k = step_index(stamp_ns, dt_s)
    k0 = step_index(previous_ns, dt_s)
    if k is not None and k0 is not None:
        return dt_s * (k - k0)
    return (stamp_ns - previous_ns) * 1e-9


# --- per-message decoders -----------------------------------------------------------------
def _finite(topic: str, values: Arr) -> Arr:
    if not np.all(np.isfinite(values)):
        raise DecodeError(f'{topic}: a field is not finite ({values.tolist()})')
    return values


def _frame(topic: str, got: str, want: str) -> None:
    if got != want:
        raise DecodeError(f'{topic}: frame {got!r}, expected {want!r}')


def _xyz(v: Any) -> tuple[float, float, float]:
    return (float(v.x), float(v.y), float(v.z))


def decode_odom(msg: Any) -> Arr:
    """The rigid state ``x[0:12]`` (rwy position, body FRD velocity, phi/theta/psi, body
    rates) from nav_msgs/Odometry in ``runway`` / ``base_link``."""
    _frame('odom', msg.header.frame_id, C.FRAME_RUNWAY)
    _frame('odom child', msg.child_frame_id, C.FRAME_BASE_LINK)
    pose = msg.pose.pose
    twist = msg.twist.twist
    o = pose.orientation
    raw = np.array([*_xyz(pose.position), *_xyz(twist.linear), *_xyz(twist.angular),
                    float(o.x), float(o.y), float(o.z), float(o.w)])
    _finite('odom', raw)
    if not np.any(raw[9:13]):
        raise DecodeError('odom: the orientation quaternion is zero')
    x = np.empty(L.NX_RIGID)
    x[L.X_P_RWY_M:L.X_P_RWY_M + 3] = C.rwy_from_runway(raw[0:3])
    x[L.X_V_BODY_MPS:L.X_V_BODY_MPS + 3] = C.frd_from_flu(raw[3:6])
    x[L.X_OMEGA_BODY_RADPS:L.X_OMEGA_BODY_RADPS + 3] = C.frd_from_flu(raw[6:9])
    phi, theta, psi = C.euler_rwy_from_quaternion(raw[9:13])
    x[L.X_EULER_RAD:L.X_EULER_RAD + 3] = (float(phi), float(theta), float(psi))
    return x


def decode_airspeed(msg: Any) -> Arr:
    """Velocity w.r.t. the air mass, body FRD (m/s), from geometry_msgs/Vector3Stamped."""
    _frame('airspeed', msg.header.frame_id, C.FRAME_BASE_LINK)
    return C.frd_from_flu(_finite('airspeed', np.array(_xyz(msg.vector))))


def decode_accel(msg: Any) -> Arr:
    """Load factor (body FRD, n_z = 1 level) and angular acceleration (rad/s^2, FRD), (6,),
    from the specific force and angular acceleration of geometry_msgs/AccelStamped."""
    _frame('accel', msg.header.frame_id, C.FRAME_BASE_LINK)
    raw = _finite('accel', np.array([*_xyz(msg.accel.linear), *_xyz(msg.accel.angular)]))
    return np.concatenate([C.load_factor_body(raw[0:3]), C.frd_from_flu(raw[3:6])])


def _joint_values(topic: str, names: Sequence[str], values: Sequence[float],
                  wanted: Sequence[str]) -> Arr:
    names = list(names)
    if len(values) != len(names):
        raise DecodeError(f'{topic}: {len(names)} names but {len(values)} values')
    try:
        idx = [names.index(n) for n in wanted]
    except ValueError:
        missing = sorted(set(wanted) - set(names))
        raise DecodeError(f'{topic}: missing joints {missing} (have {names})') from None
    return _finite(topic, np.asarray(values, dtype=np.float64)[idx])


def decode_surfaces(msg: Any) -> Arr:
    """Actuator positions in the core's order (``layout.ACTUATOR_NAMES``), SI, from
    sensor_msgs/JointState ``position``."""
    return _joint_values('surfaces', msg.name, msg.position, L.ACTUATOR_NAMES)


def decode_struts(msg: Any, leg_names: Sequence[str]) -> Arr:
    """Per leg (rows in ``leg_names`` order) stroke (m), stroke rate (m/s) and axial strut
    force (N), from sensor_msgs/JointState position, velocity, effort."""
    cols = [_joint_values('struts', msg.name, seq, leg_names)
            for seq in (msg.position, msg.velocity, msg.effort)]
    return np.stack(cols, axis=1)


def decode_wrench(msg: Any) -> Arr:
    """Ground force on one tire, body FRD (N), from geometry_msgs/WrenchStamped."""
    _frame('wrench', msg.header.frame_id, C.FRAME_BASE_LINK)
    return C.frd_from_flu(_finite('wrench', np.array(_xyz(msg.wrench.force))))


# --- rebuilt model inputs -----------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class AirData:
    """Air data as the model computes them from the air-relative velocity."""

    airspeed_mps: float
    alpha_rad: float
    beta_rad: float
    qbar_pa: float
    mach: float


def air_data(v_air_body_mps: Arr, h_cg_m: float, runway_elevation_m: float,
             dt_isa_k: float) -> AirData:
    """Airspeed, alpha, beta, dynamic pressure and Mach of a body-axis air velocity.

    The model's own function (:func:`terminal_sim_ros.core.model.air_data`, so the floats
    agree): ``V^2 = (u^2 + w^2) + v^2``, ``alpha = atan2(w, u)``, ``beta = asin(clip(v /
    V))``, zero below 1e-9 m/s; the atmosphere (USSA 1976) at ``runway_elevation_m +
    h_cg_m``.
    """
    _, _, rho, a_sound = isa(runway_elevation_m + h_cg_m, dt_isa_k)
    _, _, vt, alpha, beta, qbar, mach = model_air_data(
        float(v_air_body_mps[0]), float(v_air_body_mps[1]), float(v_air_body_mps[2]), rho,
        a_sound)
    return AirData(vt, alpha, beta, qbar, mach)


def leg_contact(force_body_n: Arr, strut_force_n: float) -> bool:
    """The model's contact flag of one leg (tire deflected), from what is published.

    In core/model.py a leg off the ground has no tire force at all (exactly zero) and its
    strut force is the gas spring's (at least the preload, > 0); in contact the strut force
    is the tire normal force times the axis cosine, so the tire force is non-zero unless
    the deflected tire is momentarily unloaded (lifting off), when the strut force is
    exactly zero. Hence: in contact <=> the force is non-zero or the strut force is <= 0.
    Exact for every row of a run (test/nodes/test_state_decode.py).
    """
    return bool(np.any(force_body_n != 0.0) or strut_force_n <= 0.0)


@dataclass(frozen=True, slots=True)
class PilotInputs:
    """What ``pilot_step`` reads: rigid state, outputs (NaN where not carried), actuators."""

    x: Arr
    y: Arr
    act: Arr


@dataclass(frozen=True)
class StateDecoder:
    """Builds the model's ``y`` of one airplane from its decoded messages.

    Args:
        leg_names: the legs in the model's order.
        n_outputs: length of ``y`` (``layout.n_outputs``).
        runway_elevation_m, dt_isa_k: the atmosphere the model uses (packed parameters).
    """

    leg_names: tuple[str, ...]
    n_outputs: int
    runway_elevation_m: float
    dt_isa_k: float

    @staticmethod
    def from_params(params: Arr, leg_names: Sequence[str], n_points: int) -> StateDecoder:
        """The decoder of a packed parameter vector (``Simulation.p``)."""
        return StateDecoder(tuple(leg_names), L.n_outputs(len(leg_names), n_points),
                            float(params[L.P_RUNWAY_ELEVATION_M]),
                            float(params[L.P_DT_ISA_K]))

    def outputs(self, x: Arr, v_air_body_mps: Arr, accel: Arr, struts: Arr,
                tire_forces_body_n: Sequence[Arr]) -> Arr:
        """``y`` with air data, load factor, angular acceleration, CG height and per leg
        stroke, stroke rate, strut force, contact and tire force; NaN elsewhere.

        Args:
            x: rigid state (:func:`decode_odom`).
            v_air_body_mps: :func:`decode_airspeed`.
            accel: :func:`decode_accel`.
            struts: :func:`decode_struts` (rows in ``leg_names`` order).
            tire_forces_body_n: :func:`decode_wrench` of each leg, in ``leg_names`` order.
        """
        if len(tire_forces_body_n) != len(self.leg_names):
            raise DecodeError(f'{len(tire_forces_body_n)} tire forces for '
                              f'{len(self.leg_names)} legs')
        y = np.full(self.n_outputs, np.nan)
        h_cg = -float(x[L.X_P_RWY_M + 2])
        ad = air_data(v_air_body_mps, h_cg, self.runway_elevation_m, self.dt_isa_k)
        y[L.Y_ALPHA_RAD] = ad.alpha_rad
        y[L.Y_BETA_RAD] = ad.beta_rad
        y[L.Y_AIRSPEED_MPS] = ad.airspeed_mps
        y[L.Y_QBAR_PA] = ad.qbar_pa
        y[L.Y_MACH] = ad.mach
        y[L.Y_HEIGHT_CG_M] = h_cg
        y[L.Y_LOAD_FACTOR:L.Y_LOAD_FACTOR + 3] = accel[0:3]
        y[L.Y_OMEGA_DOT:L.Y_OMEGA_DOT + 3] = accel[3:6]
        y[L.Y_V_AIR_BODY_MPS:L.Y_V_AIR_BODY_MPS + 3] = v_air_body_mps
        for i, force in enumerate(tire_forces_body_n):
            o = L.Y_LEG0 + L.NY_LEG * i
            y[o + L.YL_STROKE_M] = struts[i, 0]
            y[o + L.YL_STROKE_RATE_MPS] = struts[i, 1]
            y[o + L.YL_STRUT_FORCE_N] = struts[i, 2]
            y[o + L.YL_CONTACT] = 1.0 if leg_contact(force, float(struts[i, 2])) else 0.0
            y[o + L.YL_FORCE_BODY_N:o + L.YL_FORCE_BODY_N + 3] = force
        return y

    def pilot_inputs(self, x: Arr, v_air_body_mps: Arr, accel: Arr, act: Arr, struts: Arr,
                     tire_forces_body_n: Sequence[Arr]) -> PilotInputs:
        """The three arrays ``pilot_step`` reads (copies, safe to keep)."""
        y = self.outputs(x, v_air_body_mps, accel, struts, tire_forces_body_n)
        return PilotInputs(np.array(x), y, np.array(act))


def wind_inputs(x: Arr, v_air_body_mps: Arr) -> tuple[Arr, float, float]:
    """What ``wind_step`` reads: position (rwy, m), height above the runway (m, ``-z``, as
    runner.run_loop passes it) and airspeed (m/s, as the model computes it)."""
    airspeed = air_velocity(float(v_air_body_mps[0]), float(v_air_body_mps[1]),
                            float(v_air_body_mps[2]))[2]
    p = np.array(x[L.X_P_RWY_M:L.X_P_RWY_M + 3])
    return p, -float(p[2]), airspeed


def wind_vectors(out: Arr) -> tuple[Arr, Arr]:
    """The two wind messages' vectors in ``runway`` from ``wind_step``'s ``out``: air-mass
    velocity (m/s) and angular gust rates (rad/s), as bag/messages.py encodes them."""
    return (C.runway_from_rwy(out[L.E_WIND_RWY_MPS:L.E_WIND_RWY_MPS + 3]),
            C.runway_from_rwy(out[L.E_GUST_RATE_RADPS:L.E_GUST_RATE_RADPS + 3]))


# --- the lockstep protocol's bookkeeping ---------------------------------------------------
@dataclass(frozen=True, slots=True)
class Offer(Generic[V]):
    """What one received message did to the collection.

    Attributes:
        complete: the whole set of this stamp, by topic, when this message completed it.
        stamp_ns: the message's stamp.
        reset: time went back to zero: the caller reinitialises its models first.
        stale: older than the last answered stamp: dropped.
        repeated: the completed set repeats the last answered stamp (answer it again).
        dropped_incomplete: older sets abandoned by this message.
    """

    stamp_ns: int
    complete: dict[str, V] | None = None
    reset: bool = False
    stale: bool = False
    repeated: bool = False
    dropped_incomplete: int = 0


@dataclass
class StampCollector(Generic[V]):
    """Collects, per header stamp, one value per topic until the set is complete.

    A set completes when every topic of ``topics`` has a value for its stamp; older
    incomplete sets are then abandoned (counted). Stamps older than the last completed one
    are stale, except a stamp of zero, which is a reset of the simulation (time back to the
    start). A set repeating the last completed stamp is reported as ``repeated``.
    At most ``max_pending`` incomplete sets are kept (the oldest goes first).
    """

    topics: tuple[str, ...]
    max_pending: int = 8
    last_ns: int | None = None
    _pending: dict[int, dict[str, V]] = field(default_factory=dict)

    def clear(self) -> None:
        """Forget everything (a new run)."""
        self.last_ns = None
        self._pending.clear()

    def offer(self, topic: str, stamp_ns: int, value: V) -> Offer[V]:
        """Add one message's value; see :class:`Offer` for what can happen."""
        if topic not in self.topics:
            raise KeyError(f'{topic} is not collected (topics: {self.topics})')
        reset = False
        if self.last_ns is not None and stamp_ns < self.last_ns:
            if stamp_ns != 0:
                return Offer(stamp_ns, stale=True)
            self.clear()
            reset = True
        parts = self._pending.setdefault(stamp_ns, {})
        parts[topic] = value
        dropped = 0
        if len(self._pending) > self.max_pending:
            del self._pending[min(self._pending)]
            dropped += 1
        if len(parts) < len(self.topics):
            return Offer(stamp_ns, reset=reset, dropped_incomplete=dropped)
        del self._pending[stamp_ns]
        older = [s for s in self._pending if s < stamp_ns]
        for s in older:
            del self._pending[s]
        repeated = self.last_ns == stamp_ns
        self.last_ns = stamp_ns
        return Offer(stamp_ns, complete=parts, reset=reset, repeated=repeated,
                     dropped_incomplete=dropped + len(older))


class ComputeTimes:
    """Compute time per answered set (s): the median and maximum of the last ``window``."""

    def __init__(self, window: int = 2000) -> None:
        self._times: deque[float] = deque(maxlen=window)
        self.max_s = 0.0

    def add(self, seconds: float) -> None:
        """Record one compute time."""
        self._times.append(seconds)
        self.max_s = max(self.max_s, seconds)

    @property
    def p50_s(self) -> float:
        """Median of the window (0 before the first)."""
        return float(np.median(np.fromiter(self._times, float))) if self._times else 0.0

    def counters(self, prefix: str = 'compute') -> Mapping[str, float]:
        """``{prefix}_p50_us``, ``{prefix}_max_us`` for the diagnostics."""
        return {f'{prefix}_p50_us': self.p50_s * 1e6, f'{prefix}_max_us': self.max_s * 1e6}


class Responder(Generic[V, A]):
    """The protocol side of a node answering each complete set of state messages once.

    The node hands every received message to :meth:`receive` with a function decoding it;
    a :class:`DecodeError` there is a counted rejection (the message is not used). When the
    set of a stamp is complete, ``compute(stamp_ns, parts)`` builds the answer (``None``:
    nothing to publish, counted) and ``publish(answer)`` sends it. The first answer waits,
    at most ``discovery_timeout_s``, until ``subscribers_ready()`` (so the first messages
    are recorded); :meth:`poll`, called by a timer, sends it then. A repeated stamp gets the
    same answer again (the models are not stepped twice); a stamp going back to zero calls
    ``reset()`` first; older stamps are dropped.

    Counters (for ``/diagnostics``): ``answered``, ``repeated``, ``stale_dropped``,
    ``incomplete_sets_dropped``, ``rejected_inputs`` and ``rejected_<topic>``,
    ``no_answer`` (compute gave nothing), ``resets``, ``answered_without_subscribers``.
    """

    def __init__(self, topics: Sequence[str], compute: Callable[[int, dict[str, V]], A | None],
                 publish: Callable[[A], None], reset: Callable[[], None],
                 subscribers_ready: Callable[[], bool], discovery_timeout_s: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.collector: StampCollector[tuple[V, float]] = StampCollector(tuple(topics))
        self._compute = compute
        self._publish = publish
        self._reset = reset
        self._ready = subscribers_ready
        self._timeout_s = discovery_timeout_s
        self._clock = clock
        self.counters: dict[str, int] = {k: 0 for k in (
            'answered', 'repeated', 'stale_dropped', 'incomplete_sets_dropped',
            'rejected_inputs', 'no_answer', 'resets', 'answered_without_subscribers')}
        self.times = ComputeTimes()
        self.last_error = ''
        self._first_done = False
        self._wait_since: float | None = None
        self._held: tuple[int, dict[str, tuple[V, float]]] | None = None
        self._last_answer: tuple[int, A] | None = None

    @property
    def waiting(self) -> bool:
        """A complete set waits for the subscribers."""
        return self._held is not None

    @property
    def started(self) -> bool:
        """The first answer went out (no more waiting for subscribers)."""
        return self._first_done

    def _count(self, key: str, n: int = 1) -> None:
        self.counters[key] = self.counters.get(key, 0) + n

    def receive(self, topic: str, stamp_ns: int, decode: Callable[[], V]) -> None:
        """One message of ``topic`` stamped ``stamp_ns``; ``decode()`` gives its value."""
        t0 = time.perf_counter()
        try:
            value = decode()
        except DecodeError as err:
            self._count('rejected_inputs')
            self._count(f'rejected_{topic.strip("/").replace("/", "_")}')
            self.last_error = str(err)
            return
        offer = self.collector.offer(topic, stamp_ns, (value, time.perf_counter() - t0))
        if offer.stale:
            self._count('stale_dropped')
            return
        if offer.reset:
            self._count('resets')
            self._held = None
            self._last_answer = None
            self._reset()
        if offer.dropped_incomplete:
            self._count('incomplete_sets_dropped', offer.dropped_incomplete)
        if offer.complete is None:
            return
        if offer.repeated:
            self._count('repeated')
            if self._last_answer is not None and self._last_answer[0] == stamp_ns:
                self._publish(self._last_answer[1])
            return
        if not self._first_done:
            if self._held is not None:
                self._count('incomplete_sets_dropped')
            self._held = (stamp_ns, offer.complete)
            if self._wait_since is None:
                self._wait_since = self._clock()
            self.poll()
            return
        self._answer(stamp_ns, offer.complete)

    def poll(self) -> None:
        """Send the held first answer once the subscribers are there or the wait is over."""
        if self._held is None or self._wait_since is None:
            return
        ready = self._ready()
        if not ready and self._clock() - self._wait_since < self._timeout_s:
            return
        if not ready:
            self._count('answered_without_subscribers')
        stamp, parts = self._held
        self._held = None
        self._first_done = True
        self._answer(stamp, parts)

    def _answer(self, stamp_ns: int, parts: dict[str, tuple[V, float]]) -> None:
        t0 = time.perf_counter()
        values = {k: v for k, (v, _) in parts.items()}
        try:
            answer = self._compute(stamp_ns, values)
        except DecodeError as err:
            answer = None
            self.last_error = str(err)
        if answer is None:
            self._count('no_answer')
            return
        self._publish(answer)
        self._last_answer = (stamp_ns, answer)
        self._count('answered')
        self.times.add(time.perf_counter() - t0 + sum(dt for _, dt in parts.values()))

"""The autoland node: the scenario's pilot law, once for every state the dynamics node publishes.

For each stamp ``t_k`` it collects the state topics the law reads (``/aircraft/odom``,
``/aircraft/airspeed``, ``/aircraft/accel``, ``/aircraft/surfaces``, ``/gear/struts`` and
every ``/gear/<leg>/wrench``), rebuilds the law's inputs with
:mod:`terminal_sim_ros.nodes.state_decode`, runs one step as the offline loop does once per
control period (:func:`terminal_sim_ros.runner.run_loop`)::

    mode = pilot_step(params, state, t_k, t_k - t_(k-1) (the control period the first), x, y,
                      act, cmd)

and publishes ``/controls/command`` (sensor_msgs/JointState, the eight command names of
``core.layout.ACTUATOR_NAMES``, SI positions, stamped ``t_k``: the stamp of the state it
answers) and, on every change, ``/autoland/mode`` (std_msgs/String, latched). The law's
parameters come from the same scenario, airplane and trim as the offline run
(``runner.make_simulation``, ``pilot.config.pack_pilot``); the held commands start at the
trimmed actuator positions. Bookkeeping (stale, repeated, reset stamps, rejected inputs,
the wait for subscribers) is :class:`terminal_sim_ros.nodes.state_decode.Responder`.
Parameters: :data:`PARAMS` (``config/ros/autoland.yaml``).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from terminal_sim_ros.bag import topics as T
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.errors import TerminalSimError
from terminal_sim_ros.nodes import state_decode as D
from terminal_sim_ros.nodes.common import (
    Diagnostics,
    ManagedNode,
    NodeConfigError,
    ParamSpec,
    declare_parameters,
    publish_responder_status,
    qos_profile,
    quiet_pub,
    quiet_sub,
    run_node,
)
from terminal_sim_ros.nodes.wind_node import POLL_PERIOD_S, load_run

if TYPE_CHECKING:
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

Answer = tuple['JointState', 'String | None']

PARAMS = (
    ParamSpec('scenario', 'crosswind_8mps',
              'scenario name or file; its pilot settings, airplane and trim (same as the '
              'dynamics node)'),
    ParamSpec('dt_s', 0.0, 'integration step of the dynamics node (s), the time grid of the '
              'stamps; 0: the scenario\'s', min_value=0.0, max_value=1.0),
    ParamSpec('min_subscribers', 1, 'before the first answer, wait until /controls/command '
              'has this many subscriptions (dynamics, recorder)', min_value=0,
              max_value=1000),
    ParamSpec('discovery_timeout_s', 10.0, 'longest wait for those subscribers (s); then '
              'answer anyway (counted)', min_value=0.0, max_value=3600.0),
    ParamSpec('diagnostics_period_s', 1.0, 'period of /diagnostics (s); 0: off',
              min_value=0.0, max_value=3600.0),
)


class AutolandNode(ManagedNode, Node):
    """Answers each complete state with the pilot law's commands."""

    def __init__(self) -> None:
        super().__init__('autoland_node')
        from geometry_msgs.msg import AccelStamped, Vector3Stamped, WrenchStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String

        from terminal_sim_ros.pilot.config import init_pilot_state
        from terminal_sim_ros.pilot.law import MODE_NAMES, pilot_step
        from terminal_sim_ros.runner import make_simulation, pilot_arrays
        self._joint_state = JointState
        self._string = String
        self._pilot_step = pilot_step
        self._mode_names = MODE_NAMES
        self.params = declare_parameters(self, PARAMS)
        scn, self.dt_s = load_run(self.params['scenario'], self.params['dt_s'])
        if scn.pilot is None:
            raise NodeConfigError(f'parameter scenario: {scn.name} flies no pilot '
                                  f'(controls.mode: {scn.controls_mode})')
        try:
            sim, trim = make_simulation(scn, self.dt_s)
            _, self._pp, ps0 = pilot_arrays(scn, sim, trim)
            self.control_period_s = self.dt_s * scn.run.substeps(self.dt_s)
        except (TerminalSimError, ValueError) as err:
            raise NodeConfigError(f'scenario {scn.name}: {err}') from None
        cfg = scn.pilot
        self._init_state = lambda: init_pilot_state(cfg, self._pp)  # type: ignore[arg-type]
        self._cmd0 = sim.cmd.copy()
        self.legs = sim.leg_names
        self.decoder = D.StateDecoder.from_params(sim.p, sim.leg_names, sim.n_points)
        # compile (or load from numba's cache) before anyone waits on us
        pilot_step(self._pp, ps0.copy(), 0.0, self.control_period_s, sim.x.copy(),
                   sim.y.copy(), sim.act.copy(), sim.cmd.copy())
        D.air_data(sim.y[L.Y_V_AIR_BODY_MPS:L.Y_V_AIR_BODY_MPS + 3], 10.0, 0.0, 0.0)
        self._reset()

        self._pub_cmd = self.create_publisher(JointState, T.COMMAND, qos_profile(T.SENSOR_QOS),
                                              event_callbacks=quiet_pub())
        self._pub_mode = self.create_publisher(String, T.MODE, qos_profile(T.LATCHED_QOS),
                                               event_callbacks=quiet_pub())
        wrenches = {T.wrench_topic(leg): leg for leg in self.legs}
        self.responder: D.Responder[Any, Answer] = D.Responder(
            (T.ODOM, T.AIRSPEED, T.ACCEL, T.SURFACES, T.STRUTS, *wrenches), self._compute,
            self._publish, self._reset, self._subscribers_ready,
            self.params['discovery_timeout_s'])
        qos = qos_profile(T.SENSOR_QOS)
        self._subscribe(Odometry, T.ODOM, D.decode_odom, qos)
        self._subscribe(Vector3Stamped, T.AIRSPEED, D.decode_airspeed, qos)
        self._subscribe(AccelStamped, T.ACCEL, D.decode_accel, qos)
        self._subscribe(JointState, T.SURFACES, D.decode_surfaces, qos)
        self._subscribe(JointState, T.STRUTS, lambda m: D.decode_struts(m, self.legs), qos)
        for topic in wrenches:
            self._subscribe(WrenchStamped, topic, D.decode_wrench, qos)
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self._poll_timer = self.create_timer(POLL_PERIOD_S, self._poll, clock=wall)
        self.diagnostics = Diagnostics(self, 0.0)
        self.diagnostics.extra['scenario'] = scn.name
        self.diagnostics.extra['mode'] = 'none'
        self.diagnostics.set(Diagnostics.OK, 'waiting for the first state')
        if self.params['diagnostics_period_s'] > 0.0:
            self.create_timer(self.params['diagnostics_period_s'], self.publish_diagnostics,
                              clock=wall)
        self.get_logger().info(f'autoland of {scn.name} ready (control period '
                               f'{self.control_period_s} s, legs {", ".join(self.legs)})')

    def _subscribe(self, msg_type: Any, topic: str, decode: Any, qos: Any) -> None:
        def callback(msg: Any) -> None:
            self.responder.receive(topic, D.header_stamp_ns(msg.header), lambda: decode(msg))
        self.create_subscription(msg_type, topic, callback, qos, event_callbacks=quiet_sub())

    # --- the protocol hooks -------------------------------------------------------------
    def _poll(self) -> None:
        self.responder.poll()
        if self.responder.started:
            self.destroy_timer(self._poll_timer)   # out of the wait set for good

    def _subscribers_ready(self) -> bool:
        return self._pub_cmd.get_subscription_count() >= self.params['min_subscribers']

    def _reset(self) -> None:
        self._ps = self._init_state()
        self._cmd = self._cmd0.copy()
        self._mode = -1
        self._previous_ns: int | None = None
        self._last_mode_msg: Any = None

    def _compute(self, stamp_ns: int, parts: dict[str, Any]) -> Answer:
        forces = [parts[T.wrench_topic(leg)] for leg in self.legs]
        inp = self.decoder.pilot_inputs(parts[T.ODOM], parts[T.AIRSPEED], parts[T.ACCEL],
                                        parts[T.SURFACES], parts[T.STRUTS], forces)
        dt = (self.control_period_s if self._previous_ns is None
              else D.time_step_s(stamp_ns, self._previous_ns, self.dt_s))
        mode = self._pilot_step(self._pp, self._ps, D.sim_time_s(stamp_ns, self.dt_s), dt,
                                inp.x, inp.y, inp.act, self._cmd)
        self._previous_ns = stamp_ns
        cmd = self._joint_state()
        cmd.header.stamp.sec, cmd.header.stamp.nanosec = divmod(stamp_ns, D.NS_PER_S)
        cmd.name = list(L.ACTUATOR_NAMES)
        cmd.position = [float(v) for v in self._cmd]
        mode_msg = None
        if mode != self._mode:
            self._mode = mode
            mode_msg = self._string(data=self._mode_names.get(int(mode), str(mode)))
            self.diagnostics.extra['mode'] = mode_msg.data
        return cmd, mode_msg

    def _publish(self, answer: Answer) -> None:
        cmd, mode_msg = answer
        # the mode first: a recorder logs it before the /clock of the next period
        if mode_msg is not None and mode_msg is not self._last_mode_msg:
            self._pub_mode.publish(mode_msg)
            self._last_mode_msg = mode_msg
        self._pub_cmd.publish(cmd)

    def publish_diagnostics(self) -> None:
        """Counters, current mode and status on ``/diagnostics``."""
        publish_responder_status(self.diagnostics, self.responder)


def main(args: Sequence[str] | None = None) -> int:
    """Console script ``autoland_node``."""
    return run_node(AutolandNode, args)


if __name__ == '__main__':
    sys.exit(main())

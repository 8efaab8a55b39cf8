"""The wind and autoland nodes over DDS answer an offline run's states as the run did.

The two nodes run as processes (``python -m terminal_sim_ros.nodes.<name>``); this test plays
the dynamics node in lockstep: for each control period of the first seconds of
crosswind_8mps it publishes the state messages the offline pilot and wind read (encoded with
MessageEncoder, published as bytes), waits for the command and both wind messages stamped
with that period, then goes on. Checked: the wind messages are byte for byte the offline
bag's, the commands are the run's recorded commands (to the 1e-7 rad of the qbar height,
test/nodes/test_state_decode.py), the mode is latched; a NaN in the odometry, a stale stamp
and an incomplete set are counted on /diagnostics, not answered and not fatal; time back to
zero resets both models (the first answers again); SIGINT ends both with exit code 0.
The external-autopilot example (examples/external_autopilot.py, public contract only)
answers every state with a command of its stamp.
"""

from __future__ import annotations

import ast
import math
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from terminal_sim_ros.bag.messages import MessageEncoder, Rows, topic_fields
from terminal_sim_ros.bag.msgdefs import typestore
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.model import derivatives
from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.nodes.common import qos_profile
from terminal_sim_ros.runner import RunResult, make_simulation, run_scenario
from terminal_sim_ros.scenario import load_scenario

from ros_graph_helpers import HANG_S, NodeProcess, wait_until

SCENARIO = 'crosswind_8mps'
PERIODS = 150                    # 3 s at the 50 Hz control rate
PARAMS = {'scenario': SCENARIO, 'min_subscribers': 1, 'diagnostics_period_s': 0.2}


def pilot_view_rows(result: RunResult) -> Rows:
    """What the offline loop's pilot and wind read at each control period (as in
    test/nodes/test_state_decode.py): x of the period with its outputs, evaluated with the
    actuators at that instant in the wind in force."""
    sim = make_simulation(result.scenario)[0]
    h = result.history
    ks = np.arange(0, len(h.time_s) - 1, result.substeps)
    prev = np.maximum(ks - 1, 0)
    act, env = h.act[prev].copy(), h.env[prev].copy()
    act[0], env[0] = sim.act, h.env[0]
    y = np.zeros((len(ks), h.y.shape[1]))
    xdot = np.zeros_like(h.x[0])
    for i, k in enumerate(ks):
        derivatives(h.x[k], act[i], env[i], sim.p, sim.aero_arrays, xdot, y[i], True)
    return Rows(h.time_s[ks], h.x[ks], act, y, env)


def encode(rows: Rows, result: RunResult, command: bool = False) -> dict[str, list[bytes]]:
    h = result.history
    specs = T.contract(h.leg_names, h.point_names, command=command)
    fields = topic_fields(rows, make_simulation(result.scenario)[0].p, h.leg_names,
                          h.point_names)
    enc = MessageEncoder(specs, h.leg_names, h.point_names)
    return {s.name: enc.encode(s.name, rows.n, fields[s.name]) for s in specs
            if s.name in enc.layouts}


class FakeDynamics:
    """The test's node: publishes state sets, collects the answers by stamp."""

    def __init__(self, legs: tuple[str, ...]) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import AccelStamped, Vector3Stamped, WrenchStamped
        from nav_msgs.msg import Odometry
        from rclpy.executors import SingleThreadedExecutor
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node('fake_dynamics', context=self.ctx)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        qos = qos_profile(T.SENSOR_QOS)
        types: dict[str, Any] = {T.ODOM: Odometry, T.AIRSPEED: Vector3Stamped,
                                 T.ACCEL: AccelStamped, T.SURFACES: JointState,
                                 T.STRUTS: JointState}
        types |= {T.wrench_topic(leg): WrenchStamped for leg in legs}
        self.topics = list(types)
        self.pubs = {t: self.node.create_publisher(m, t, qos) for t, m in types.items()}
        self.store = typestore()
        self.answers: dict[str, dict[int, bytes]] = {T.WIND: {}, T.WIND_RATE: {},
                                                      T.COMMAND: {}}
        for topic, msg in ((T.WIND, Vector3Stamped), (T.WIND_RATE, Vector3Stamped),
                           (T.COMMAND, JointState)):
            self.node.create_subscription(msg, topic, self._collector(topic), qos, raw=True)
        self.modes: list[str] = []
        self.node.create_subscription(String, T.MODE, lambda m: self.modes.append(m.data),
                                      qos_profile(T.LATCHED_QOS))
        self.status: dict[str, dict[str, str]] = {}
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics,
                                      qos_profile(T.SENSOR_QOS))

    def _collector(self, topic: str) -> Callable[[bytes], None]:
        msgtype = {T.COMMAND: 'sensor_msgs/msg/JointState'}.get(
            topic, 'geometry_msgs/msg/Vector3Stamped')

        def on_raw(raw: bytes) -> None:
            stamp = self.store.deserialize_cdr(bytes(raw), msgtype).header.stamp
            self.answers[topic][stamp.sec * 1_000_000_000 + stamp.nanosec] = bytes(raw)
        return on_raw

    def _on_diagnostics(self, msg: Any) -> None:
        for st in msg.status:
            self.status[st.name] = {kv.key: kv.value for kv in st.values}

    def spin_until(self, pred: Callable[[], bool], timeout_s: float) -> bool:
        end = time.monotonic() + timeout_s
        while not pred() and time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)
        return pred()

    def answered(self, stamp: int) -> bool:
        return all(stamp in a for a in self.answers.values())

    def publish_set(self, raw: dict[str, list[bytes]], k: int,
                    odom: Any | None = None) -> None:
        for t in self.topics:
            if t == T.ODOM and odom is not None:
                self.pubs[t].publish(odom)
            else:
                self.pubs[t].publish(raw[t][k])

    def counter(self, node: str, key: str) -> int:
        return int(self.status.get(node, {}).get(key, '-1'))

    def close(self) -> None:
        import rclpy
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


def test_wind_and_autoland_answer_the_offline_states(nodes: list[NodeProcess]) -> None:
    nodes.append(NodeProcess('wind_node', PARAMS))
    nodes.append(NodeProcess('autoland_node', PARAMS))
    scn = load_scenario(SCENARIO)
    result = run_scenario(scn, duration_s=(PERIODS + 3) * scn.run.period_s())
    h = result.history
    rows = pilot_view_rows(result)
    raw = encode(rows, result)
    offline = encode(Rows.from_history(h, h.extra['cmd']).every(result.substeps), result,
                     command=True)
    stamps = [int(s) for s in np.rint(rows.time_s * 1e9)]
    cmd_rec = h.extra['cmd'][::result.substeps]
    dyn = FakeDynamics(h.leg_names)
    try:
        def matched() -> bool:
            subs = all(p.get_subscription_count() >= (2 if t in (T.ODOM, T.AIRSPEED) else 1)
                       for t, p in dyn.pubs.items())
            return subs and all(dyn.node.count_publishers(t) >= 1 for t in dyn.answers)
        assert dyn.spin_until(matched, HANG_S), [n.module for n in nodes if n.proc.poll()]

        round_trip_s = []
        for k in range(PERIODS):
            t0 = time.perf_counter()
            dyn.publish_set(raw, k)
            assert dyn.spin_until(lambda k=k: dyn.answered(stamps[k]), HANG_S), \
                f'no answer for period {k}: {[sorted(a)[-1:] for a in dyn.answers.values()]}'
            round_trip_s.append(time.perf_counter() - t0)
        for k in range(PERIODS):
            s = stamps[k]
            assert dyn.answers[T.WIND][s] == offline[T.WIND][k], f'wind, period {k}'
            assert dyn.answers[T.WIND_RATE][s] == offline[T.WIND_RATE][k], f'rate, period {k}'
        cmds = [dyn.store.deserialize_cdr(dyn.answers[T.COMMAND][s], 'sensor_msgs/msg/JointState')
                for s in stamps[:PERIODS]]
        assert all(tuple(c.name) == L.ACTUATOR_NAMES and c.header.frame_id == '' for c in cmds)
        diff = np.abs(np.array([c.position for c in cmds]) - cmd_rec[:PERIODS])
        assert diff.max() < 1e-12, diff.max(axis=1)
        assert dyn.spin_until(lambda: dyn.modes == ['approach'], HANG_S), dyn.modes

        # a NaN in the odometry: rejected and counted, the set stays incomplete, no answer
        from nav_msgs.msg import Odometry
        from rclpy.serialization import deserialize_message
        bad = deserialize_message(raw[T.ODOM][PERIODS], Odometry)
        bad.pose.pose.position.x = math.nan
        dyn.publish_set(raw, PERIODS, odom=bad)
        assert not dyn.spin_until(lambda: stamps[PERIODS] in dyn.answers[T.WIND]
                                  or stamps[PERIODS] in dyn.answers[T.COMMAND], 1.0)
        dyn.publish_set(raw, 5)                          # stale: older than the last answer
        dyn.publish_set(raw, PERIODS + 1)                # the next state is answered
        assert dyn.spin_until(lambda: dyn.answered(stamps[PERIODS + 1]), HANG_S)
        for name in ('wind_node', 'autoland_node'):
            def counted(name: str = name) -> bool:
                return (dyn.counter(name, 'rejected_inputs') >= 1
                        and dyn.counter(name, 'rejected_aircraft_odom') >= 1
                        and dyn.counter(name, 'incomplete_sets_dropped') >= 1
                        and dyn.counter(name, 'stale_dropped') >= 1
                        and dyn.counter(name, 'answered') == PERIODS + 1)
            assert dyn.spin_until(counted, HANG_S), (name, dyn.status.get(name))
            assert float(dyn.status[name]['compute_p50_us']) > 0.0
        assert dyn.status['autoland_node']['mode'] == 'approach'

        # time back to zero: both models start again and give the first answers again
        first = {t: a[stamps[0]] for t, a in dyn.answers.items()}
        for a in dyn.answers.values():
            a.clear()
        dyn.publish_set(raw, 0)
        assert dyn.spin_until(lambda: dyn.answered(stamps[0]), HANG_S)
        assert {t: a[stamps[0]] for t, a in dyn.answers.items()} == first
        assert all(n.proc.poll() is None for n in nodes), 'a node died on bad input'
        p50 = float(np.median(round_trip_s)) * 1e3
        print(f'lockstep round trip: median {p50:.2f} ms, max {max(round_trip_s) * 1e3:.2f} '
              f'ms; compute p50 wind {dyn.status["wind_node"]["compute_p50_us"]} us, '
              f'autoland {dyn.status["autoland_node"]["compute_p50_us"]} us, max '
              f'{dyn.status["wind_node"]["compute_max_us"]} / '
              f'{dyn.status["autoland_node"]["compute_max_us"]} us')
    finally:
        dyn.close()
    for n in nodes:
        assert n.stop() == 0, f'{n.module} exit code'
    assert wait_until(lambda: all(n.proc.poll() is not None for n in nodes), HANG_S)


def test_external_autopilot_example_answers_each_state_with_its_stamp() -> None:
    example = Path(__file__).parents[2] / 'examples' / 'external_autopilot.py'
    imported = {(n.module if isinstance(n, ast.ImportFrom) else a.name).split('.')[0]
                for n in ast.walk(ast.parse(example.read_text())) if isinstance(
                    n, (ast.Import, ast.ImportFrom)) for a in getattr(n, 'names', [])}
    assert 'terminal_sim_ros' not in imported, 'the example uses the public contract only'
    scn = load_scenario(SCENARIO)
    result = run_scenario(scn, duration_s=0.5)
    rows = pilot_view_rows(result)
    raw = encode(rows, result)
    stamps = [int(s) for s in np.rint(rows.time_s * 1e9)]
    proc = subprocess.Popen([sys.executable, str(example)], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    dyn = FakeDynamics(result.history.leg_names)
    try:
        ok = dyn.spin_until(lambda: dyn.pubs[T.ODOM].get_subscription_count() >= 1
                            and dyn.pubs[T.AIRSPEED].get_subscription_count() >= 1
                            and dyn.node.count_publishers(T.COMMAND) >= 1, 20.0)
        assert ok, 'the example did not come up'
        for k in range(rows.n):
            dyn.publish_set(raw, k)
            assert dyn.spin_until(lambda k=k: stamps[k] in dyn.answers[T.COMMAND], 5.0), k
        cmds = [dyn.store.deserialize_cdr(dyn.answers[T.COMMAND][s],
                                          'sensor_msgs/msg/JointState') for s in stamps]
        assert all(tuple(c.name) == L.ACTUATOR_NAMES for c in cmds)
        pos = np.array([c.position for c in cmds])
        lo, hi = [-0.436, -0.349, -0.436, 0.0, 0.0, 0.0, 0.0, 0.0], [0.262, 0.349, 0.436,
                                                                     0.524, 1.0, 0.0, 0.0, 0.0]
        assert np.all(np.isfinite(pos)) and np.all(pos >= lo) and np.all(pos <= hi)
        assert np.all(pos[:, 1] < 0.0), 'the start is banked left: the aileron rolls right'
    finally:
        dyn.close()
        proc.send_signal(2)
        assert proc.wait(timeout=HANG_S) == 0, proc.stdout.read() if proc.stdout else ''

"""Commands from a best-effort publisher fly the dynamics node (its subscription is
best effort, which matches reliable and best-effort offers alike).

- a test-side autopilot publishing ``/controls/command`` best effort answers every odometry
  with the held trim commands: the lockstep run ends as the offline run with those commands
  (the summary equal), and the graph shows the subscription best effort;
- a command that never comes (the autopilot stops answering, as a lost best-effort message
  would leave a period unanswered) is a lockstep timeout: exit code 3 naming the period.
(test_dynamics_node.py flies the node from a reliable publisher.)
"""

from __future__ import annotations

import json
import struct
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.interface.stamps import sec_nanosec

from ros_graph_helpers import NodeProcess, SpinningNode, wait_until

SCENARIO = 'crosswind_8mps'
PERIOD_NS = 20_000_000


class BestEffortAutopilot(SpinningNode):
    """A test-side rclpy node (own context, spinning in a thread) answering each odometry
    with ``command`` stamped as the odometry, published best effort; it stops answering
    after ``answers`` odometries (``None``: never)."""

    def __init__(self, command: list[float], answers: int | None = None) -> None:
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState

        from terminal_sim_ros.core import layout as L
        from terminal_sim_ros.nodes.common import qos_profile
        self.names = list(L.ACTUATOR_NAMES)
        self.command = command
        self.answers = answers
        self.sent = 0
        self.open_node('best_effort_autopilot')
        self.JointState = JointState
        self.pub = self.node.create_publisher(
            JointState, T.COMMAND, qos_profile(T.Qos(reliability=T.Reliability.BEST_EFFORT)))
        self.node.create_subscription(Odometry, T.ODOM, self._on_odom,
                                      qos_profile(T.SENSOR_QOS), raw=True)
        self.start_spinning()

    def _on_odom(self, raw: bytes) -> None:
        if self.answers is not None and self.sent >= self.answers:
            return
        sec, nsec = struct.unpack_from('<iI', raw, 4)
        msg = self.JointState()
        s, ns = sec_nanosec(sec * 1_000_000_000 + nsec)
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(s), int(ns)
        msg.name = self.names
        msg.position = self.command
        self.pub.publish(msg)
        self.sent += 1

    def command_qos(self) -> tuple[set[str], set[str]]:
        """The reliability of the publishers and subscriptions of ``/controls/command``."""
        pubs = {i.qos_profile.reliability.name for i in
                self.node.get_publishers_info_by_topic(T.COMMAND)}
        subs = {i.qos_profile.reliability.name for i in
                self.node.get_subscriptions_info_by_topic(T.COMMAND)}
        return pubs, subs

    def close(self) -> None:
        self.close_node()


@pytest.fixture(scope='module')
def held_command() -> list[float]:
    from terminal_sim_ros.runner import make_simulation
    from terminal_sim_ros.scenario import load_scenario
    sim, _ = make_simulation(load_scenario(SCENARIO))
    return [float(v) for v in sim.cmd]


@pytest.fixture
def autopilot(request: pytest.FixtureRequest, held_command: list[float]
              ) -> Iterator[BestEffortAutopilot]:
    a = BestEffortAutopilot(held_command, getattr(request, 'param', None))
    yield a
    a.close()


def _lockstep(**extra: object) -> dict[str, object]:
    params: dict[str, object] = {'scenario': SCENARIO, 'mode': 'lockstep',
                                 'use_wind_topic': False, 'lockstep_timeout_s': 20.0,
                                 'discovery_grace_s': 0.2, 'exit_ack_timeout_s': 0.5}
    params.update(extra)
    return params


def test_a_best_effort_autopilot_flies_the_lockstep_run(
        nodes: list[NodeProcess], autopilot: BestEffortAutopilot, tmp_path: Path) -> None:
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    out = tmp_path / 'summary.json'
    proc = NodeProcess('dynamics_node', _lockstep(duration_s=1.0, summary_file=str(out)))
    nodes.append(proc)
    assert wait_until(lambda: autopilot.command_qos()[1] != set(), 60.0)
    assert autopilot.command_qos() == ({'BEST_EFFORT'}, {'BEST_EFFORT'})
    assert proc.wait(120.0) == 0, proc.output()
    s: dict[str, Any] = json.loads(out.read_text())
    s.pop('wall_s')
    assert s.pop('graph')['sim_time_s'] == 1.0
    ref = run_scenario(replace(load_scenario(SCENARIO), pilot=None), duration_s=1.0)
    e = json.loads(json.dumps(ref.summary.to_dict()))
    e.pop('wall_s')
    assert s == e
    assert autopilot.sent == 51


@pytest.mark.parametrize('autopilot', [10], indirect=True)
def test_a_missing_best_effort_command_is_a_lockstep_timeout(
        nodes: list[NodeProcess], autopilot: BestEffortAutopilot) -> None:
    proc = NodeProcess('dynamics_node', _lockstep(duration_s=1.0, lockstep_timeout_s=1.0))
    nodes.append(proc)
    assert proc.wait(120.0) == 3
    out = proc.output()
    assert autopilot.sent == 10
    assert 'lockstep timeout at t=0.200 s' in out and T.COMMAND in out, out

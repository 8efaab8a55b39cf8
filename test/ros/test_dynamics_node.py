"""The dynamics node over real DDS (nodes/dynamics_node.py), and its closed loop without DDS.

What is checked, against the graph's contract (the issue "ROS 2 node graph"):

- (the session it drives, period by period, is tested without DDS in test/session);
- lockstep with an external autopilot (a test-side rclpy node answering every
  ``/aircraft/odom`` with a JointState stamped with the odometry's stamp): the run equals the
  offline run with the same held commands (odometry bytes as the offline bag's, summary as
  ``run_scenario``'s); bad commands (NaN, infinity, unknown names, length mismatch,
  out-of-range, stale and future stamps) injected before every good answer are counted on
  ``/diagnostics`` and leave the trajectory unchanged;
- the node advances only on answers; ``~/pause`` and ``~/reset`` work, and with
  ``autostart`` false it publishes nothing until ``~/pause`` false;
- a missing answer (the command; with ``use_wind_topic`` the gust rates) ends the node with
  exit code 3 and an ERROR status naming what is missing and the simulation time;
- a NaN state (from an absurd wind on the wind topic) ends it with exit code 4 and an ERROR;
- paced at real-time factor 4, with the package's parameter file
  (config/ros/dynamics.yaml, which lists every parameter), it runs to the end publishing
  every period's /clock in order (the achieved real-time factor and the tick jitter depend
  on the machine's load: bench/bench_graph.py measures them);
- bad parameters exit with code 2 and one line.
"""

from __future__ import annotations

import json
import math
import struct
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pytest

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.interface.stamps import sec_nanosec

from ros_graph_helpers import HANG_S, NodeProcess, SpinningNode, wait_until

SCENARIO = 'crosswind_8mps'          # control period 0.02 s = 4 steps of 0.005 s
PARAMS_FILE = Path(__file__).resolve().parents[2] / 'config' / 'ros' / 'dynamics.yaml'
EXIT_ACK_TIMEOUT_S = 0.5             # the tests read every final status before the node exits
PERIOD_NS = 20_000_000
NAMES = list(L.ACTUATOR_NAMES)

def _refuse(name: str) -> Any:
    """A ``parse_constant`` that refuses NaN and Infinity (not JSON, RFC 8259)."""
    raise ValueError(f'not JSON: {name}')



def test_params_file_lists_every_parameter_with_its_default() -> None:
    import yaml

    from terminal_sim_ros.nodes.dynamics_node import PARAMETERS
    values = yaml.safe_load(PARAMS_FILE.read_text())['dynamics_node']['ros__parameters']
    assert list(values) == [p.name for p in PARAMETERS]
    for p in PARAMETERS:
        assert values[p.name] == p.default and type(values[p.name]) is type(p.default), p.name
    text = PARAMS_FILE.read_text()
    for p in PARAMETERS:                     # a comment line right above every parameter
        lines = text.splitlines()
        i = next(k for k, line in enumerate(lines) if line.strip().startswith(f'{p.name}:'))
        assert lines[i - 1].strip().startswith('#'), p.name


def test_summary_flattens_to_diagnostic_strings() -> None:
    from terminal_sim_ros.nodes.dynamics_node import flatten_summary
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    summary = run_scenario(load_scenario(SCENARIO)).summary.to_dict()
    flat = flatten_summary(summary)
    assert flat['touchdown.order'] == 'left,right,nose'
    assert flat['touchdown.time_s'] == repr(summary['touchdown']['time_s'])
    assert float(flat['gear.left.max_vertical_n']) == summary['gear']['left']['max_vertical_n']
    assert float(flat['clearance_min_m.left_wingtip']) > 0.5
    assert flat['stopped'] == 'true' and flat['steps'] == str(summary['steps'])
    assert flat['pilot_modes.0.mode'] == 'approach'
    assert flat['bounces'] == '0'
    assert all(isinstance(v, str) for v in flat.values())


# --- DDS ---------------------------------------------------------------------------------------
def _stamp_of(raw: bytes) -> int:
    """Header stamp (ns) of a serialized stamped message (CDR: 4-byte header, sec, nanosec)."""
    sec, nsec = struct.unpack_from('<iI', raw, 4)
    return sec * 1_000_000_000 + nsec


@dataclass
class Status:
    level: int
    message: str
    values: dict[str, str]
    wall_s: float


@dataclass
class Peer(SpinningNode):
    """A test-side rclpy node in its own context: an external autopilot answering odometry,
    a recorder of odometry/clock/diagnostics, and a service client; spins in a thread."""

    answer: Callable[[int], list[tuple[int, list[str], list[float]]]] | None = None
    wind: Callable[[int], list[tuple[str, int, tuple[float, float, float]]]] | None = None
    odom: list[tuple[int, bytes, float]] = field(default_factory=list)
    clock: list[tuple[int, float]] = field(default_factory=list)
    statuses: list[Status] = field(default_factory=list)

    def __post_init__(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Vector3Stamped
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState
        from std_srvs.srv import SetBool, Trigger

        from terminal_sim_ros.nodes.common import qos_profile
        self.open_node('test_autopilot')
        q = qos_profile(T.SENSOR_QOS)
        self.JointState = JointState
        self.pub = self.node.create_publisher(JointState, T.COMMAND, q)
        self.Vector3Stamped = Vector3Stamped
        self.wind_pubs = {t: self.node.create_publisher(Vector3Stamped, t, q)
                          for t in (T.WIND, T.WIND_RATE)}
        self.node.create_subscription(Odometry, T.ODOM, self._on_odom, q, raw=True)
        self.node.create_subscription(Clock, T.CLOCK, self._on_clock, q)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, q)
        self.reset_client = self.node.create_client(Trigger, '/dynamics_node/reset')
        self.pause_client = self.node.create_client(SetBool, '/dynamics_node/pause')
        self.Trigger, self.SetBool = Trigger, SetBool
        self.start_spinning()

    def _on_odom(self, raw: bytes) -> None:
        stamp = _stamp_of(raw)
        with self.lock:
            self.odom.append((stamp, bytes(raw), time.monotonic()))
            answer, wind = self.answer, self.wind
        if wind is not None:
            for topic, stamp_ns, v in wind(stamp):
                msg = self.Vector3Stamped()
                sec, nsec = sec_nanosec(stamp_ns)
                msg.header.stamp.sec, msg.header.stamp.nanosec = int(sec), int(nsec)
                msg.header.frame_id = 'runway'
                msg.vector.x, msg.vector.y, msg.vector.z = v
                self.wind_pubs[topic].publish(msg)
        if answer is not None:
            for stamp_ns, names, pos in answer(stamp):
                self.send(stamp_ns, names, pos)

    def send(self, stamp_ns: int, names: list[str], positions: list[float]) -> None:
        msg = self.JointState()
        sec, nsec = sec_nanosec(stamp_ns)
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(sec), int(nsec)
        msg.name = list(names)
        msg.position = [float(v) for v in positions]
        self.pub.publish(msg)

    def _on_clock(self, msg: Any) -> None:
        with self.lock:
            self.clock.append((msg.clock.sec * 1_000_000_000 + msg.clock.nanosec,
                               time.monotonic()))

    def _on_diag(self, msg: Any) -> None:
        for st in msg.status:
            if st.name == 'dynamics_node':
                with self.lock:
                    self.statuses.append(Status(st.level[0] if isinstance(st.level, bytes)
                                                else int(st.level), st.message,
                                                {kv.key: kv.value for kv in st.values},
                                                time.monotonic()))

    def n_odom(self) -> int:
        with self.lock:
            return len(self.odom)

    def last_status(self) -> Status | None:
        with self.lock:
            return self.statuses[-1] if self.statuses else None

    def call(self, client: Any, request: Any, timeout_s: float = HANG_S) -> Any:
        assert client.wait_for_service(timeout_sec=timeout_s)
        fut = client.call_async(request)
        assert wait_until(fut.done, timeout_s)
        return fut.result()

    def pause(self, on: bool) -> Any:
        return self.call(self.pause_client, self.SetBool.Request(data=on))

    def reset(self) -> Any:
        return self.call(self.reset_client, self.Trigger.Request())

    def close(self) -> None:
        self.close_node(HANG_S)


@pytest.fixture
def peer() -> Iterator[Peer]:
    p = Peer()
    yield p
    p.close()


@pytest.fixture(scope='module')
def held_command() -> list[float]:
    """The scenario's initial actuator commands (the trim), as the autopilot holds them."""
    from terminal_sim_ros.runner import make_simulation
    from terminal_sim_ros.scenario import load_scenario
    sim, _ = make_simulation(load_scenario(SCENARIO))
    return [float(v) for v in sim.cmd]


def lockstep(**extra: object) -> dict[str, object]:
    params: dict[str, object] = {'scenario': SCENARIO, 'mode': 'lockstep',
                                 'use_wind_topic': False, 'lockstep_timeout_s': 20.0,
                                 'diagnostics_period_s': 0.2, 'discovery_grace_s': 0.2,
                                 'exit_ack_timeout_s': EXIT_ACK_TIMEOUT_S}
    params.update(extra)
    return params


def _run_to_end(nodes: list[NodeProcess], peer: Peer, params: dict[str, object],
                timeout_s: float = HANG_S) -> NodeProcess:
    proc = NodeProcess('dynamics_node', params)
    nodes.append(proc)
    code = proc.wait(timeout_s)
    assert code == 0, proc.output()
    assert wait_until(lambda: (s := peer.last_status()) is not None
                      and s.message.startswith('finished'), HANG_S)
    return proc


def test_lockstep_equals_offline_and_bad_commands_change_nothing(
        nodes: list[NodeProcess], peer: Peer, held_command: list[float],
        tmp_path: Path) -> None:
    from terminal_sim_ros.bag.messages import MessageEncoder, Rows, topic_fields
    from terminal_sim_ros.core.aircraft import pack_params
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    duration_s = 1.0
    good = (NAMES, held_command)

    def clean(stamp: int) -> list[tuple[int, list[str], list[float]]]:
        return [(stamp, *good)]

    def dirty(stamp: int) -> list[tuple[int, list[str], list[float]]]:
        bad = [
            (stamp, ['throttle'], [math.inf]),                   # non_finite (full power)
            (stamp, ['elevator', 'aileron'], [math.nan, math.nan]),
            (stamp, ['elevator_trim', 'spoiler'], [0.3, 0.3]),   # unknown names only
            (stamp, ['elevator', 'aileron'], [0.3]),             # length mismatch
            (stamp - 100_000_000, NAMES, [0.3] * 8),             # stale (0.05 s allowed)
            (stamp + PERIOD_NS, NAMES, [0.3] * 8),               # future
            (stamp, ['brake_left', 'brake_right'], [-0.5, -3.0]),  # clipped to the held 0
        ]
        return bad + [(stamp, *good)]

    summaries = {}
    odoms = {}
    finals = {}
    for name, answer in (('clean', clean), ('dirty', dirty)):
        with peer.lock:
            peer.odom.clear()
            peer.statuses.clear()
            peer.answer = answer
        out = tmp_path / f'{name}.json'
        # statuses often enough that some fall inside the (fast) run
        _run_to_end(nodes, peer, lockstep(duration_s=duration_s, command_stale_s=0.05,
                                          summary_file=str(out), diagnostics_period_s=0.02))
        summaries[name] = json.loads(out.read_text(), parse_constant=_refuse)  # valid JSON
        odoms[name] = [raw for _, raw, _ in peer.odom]
        finals[name] = peer.last_status()

    # the offline run with the same held commands (no pilot: the controls are the trim's)
    scn = load_scenario(SCENARIO)
    ref = run_scenario(replace(scn, pilot=None), duration_s=duration_s)
    expect = json.loads(json.dumps(ref.summary.to_dict()))
    for name in summaries:
        s = dict(summaries[name])
        assert s.pop('wall_s') > 0
        graph = s.pop('graph')                  # the node's own timing, not in offline runs
        assert graph['mode'] == 'lockstep' and graph['sim_time_s'] == duration_s
        e = dict(expect)
        e.pop('wall_s')
        assert s == e, name
    h = ref.history
    rows = Rows.from_history(h, h.extra['cmd']).every(ref.substeps)
    specs = T.contract(h.leg_names, h.point_names)
    fields = topic_fields(rows, pack_params(scn.aircraft, scn.options), h.leg_names,
                          h.point_names)
    offline_odom = MessageEncoder(specs, h.leg_names, h.point_names).encode(
        T.ODOM, rows.n, fields[T.ODOM])
    assert len(odoms['clean']) == rows.n == 51
    assert odoms['clean'] == offline_odom
    assert odoms['dirty'] == odoms['clean']

    clean_v, dirty_v = finals['clean'].values, finals['dirty'].values
    assert finals['clean'].level == 0
    for key in ('non_finite', 'unknown_name', 'length_mismatch', 'unstamped', 'stale',
                'future', 'wrong_stamp', 'clipped', 'commands_rejected'):
        assert clean_v[key] == '0', key
    periods = 50
    assert int(dirty_v['non_finite']) >= 3 * periods
    assert int(dirty_v['unknown_name']) >= 2 * periods
    assert int(dirty_v['length_mismatch']) >= periods
    # the stale answer (stamp - 0.1 s) is stamped 0 at t=0.1 s: unstamped
    assert int(dirty_v['stale']) + int(dirty_v['unstamped']) >= periods
    assert int(dirty_v['unstamped']) >= 1
    assert int(dirty_v['future']) >= periods
    assert int(dirty_v['clipped']) >= 2 * periods
    assert int(dirty_v['commands_rejected']) >= 6 * periods
    assert dirty_v['steps'] == clean_v['steps'] == '200'
    # the final status carries the summary
    assert dirty_v['touchdown'] == 'null' and dirty_v['stopped'] == 'false'
    assert clean_v['clearance_min_m.left_wingtip'] == repr(expect['clearance_min_m']
                                                           ['left_wingtip'])
    assert any(s.level == 1 for s in peer.statuses)          # WARN while rejecting


def test_lockstep_waits_for_answers_pause_resume_reset(
        nodes: list[NodeProcess], peer: Peer, held_command: list[float]) -> None:
    gate = {'open': True, 'limit': 10}

    def answer(stamp: int) -> list[tuple[int, list[str], list[float]]]:
        if not gate['open'] or stamp // PERIOD_NS >= gate['limit']:
            return []
        return [(stamp, NAMES, held_command)]

    peer.answer = answer
    proc = NodeProcess('dynamics_node', lockstep(duration_s=60.0, autostart=False))
    nodes.append(proc)
    # autostart false: ready but paused, nothing published until ~/pause false
    assert wait_until(lambda: (s := peer.last_status()) is not None
                      and s.message.startswith('paused (ready'), HANG_S)
    time.sleep(0.3)
    assert peer.n_odom() == 0 and not peer.clock
    assert peer.pause(False).success
    assert wait_until(lambda: peer.n_odom() >= 11, HANG_S)
    time.sleep(0.5)
    # 10 answers: states 0..10 published, nothing after
    assert peer.n_odom() == 11
    assert peer.odom[-1][0] == 10 * PERIOD_NS
    assert peer.clock[-1][0] == 10 * PERIOD_NS

    # answer the pending state: it moves on
    gate['limit'] = 40
    peer.send(10 * PERIOD_NS, NAMES, held_command)
    assert wait_until(lambda: peer.n_odom() == 41, HANG_S)
    time.sleep(0.3)
    assert peer.n_odom() == 41

    # paused: answers do not advance it, /clock stands still
    gate['limit'] = 10 ** 9
    assert peer.pause(True).success
    peer.send(40 * PERIOD_NS, NAMES, held_command)
    time.sleep(0.6)
    n_paused = peer.n_odom()
    assert n_paused == 41
    assert peer.clock[-1][0] == 40 * PERIOD_NS
    assert wait_until(lambda: (s := peer.last_status()) is not None
                      and s.message.startswith('paused'), HANG_S)
    assert peer.pause(False).success                 # the stored answer lets it go on
    assert wait_until(lambda: peer.n_odom() >= 100, HANG_S)

    # reset: back to t = 0 with the initial state's bytes
    first = peer.odom[0][1]
    gate['open'] = False
    with peer.lock:
        peer.odom.clear()
    assert peer.reset().success
    # a state answered before the gate closed may still arrive: the reset's is stamp 0
    def since_reset() -> list[tuple[int, bytes, float]]:
        with peer.lock:
            k = next((i for i, o in enumerate(peer.odom) if o[0] == 0), None)
            return [] if k is None else list(peer.odom[k:])
    assert wait_until(lambda: len(since_reset()) >= 1, HANG_S)
    assert since_reset()[0][1] == first
    gate['open'] = True
    peer.send(0, NAMES, held_command)
    assert wait_until(lambda: len(since_reset()) >= 20, HANG_S)
    assert [s for s, _, _ in since_reset()[:20]] == [k * PERIOD_NS for k in range(20)]
    assert proc.stop() == 0


@pytest.mark.parametrize('use_wind_topic', [False, True])
def test_lockstep_timeout_exits_3_with_an_error(
        nodes: list[NodeProcess], peer: Peer, held_command: list[float],
        use_wind_topic: bool) -> None:
    if use_wind_topic:
        # commands and wind velocity always, the gust rates only for the first 5 states
        peer.answer = lambda stamp: [(stamp, NAMES, held_command)]
        peer.wind = lambda stamp: [(T.WIND, stamp, (0.0, 8.0, 0.0))] + (
            [(T.WIND_RATE, stamp, (0.0, 0.0, 0.0))] if stamp < 5 * PERIOD_NS else [])
        missing, present = T.WIND_RATE, T.COMMAND
    else:
        peer.answer = lambda stamp: ([(stamp, NAMES, held_command)] if stamp < 5 * PERIOD_NS
                                     else [])
        missing, present = T.COMMAND, T.WIND_RATE
    proc = NodeProcess('dynamics_node', lockstep(duration_s=60.0, lockstep_timeout_s=1.0,
                                                 use_wind_topic=use_wind_topic))
    nodes.append(proc)
    assert wait_until(lambda: peer.n_odom() >= 6, HANG_S)
    assert proc.wait(HANG_S) == 3
    assert wait_until(lambda: (s := peer.last_status()) is not None and s.level == 2, HANG_S)
    st = peer.last_status()
    assert st is not None
    assert 'lockstep timeout' in st.message and missing in st.message
    assert present not in st.message
    assert 't=0.100' in st.message
    assert peer.n_odom() == 6                       # it never stepped past the missing answer
    assert 'lockstep timeout at t=0.100 s' in proc.output()


def test_paced_keeps_the_real_time_factor(nodes: list[NodeProcess], peer: Peer) -> None:
    rtf = 4.0
    # the package's parameter file first (every default), then the overrides
    proc = NodeProcess('dynamics_node', {'scenario': SCENARIO, 'mode': 'paced',
                                         'real_time_factor': rtf, 'duration_s': 12.0,
                                         'diagnostics_period_s': 0.5,
                                         'discovery_grace_s': 0.2,
                                         'exit_ack_timeout_s': EXIT_ACK_TIMEOUT_S},
                       extra=['--ros-args', '--params-file', str(PARAMS_FILE), '--'])
    nodes.append(proc)
    assert proc.wait(HANG_S) == 0, proc.output()
    assert wait_until(lambda: (s := peer.last_status()) is not None
                      and s.message.startswith('finished'), HANG_S)
    with peer.lock:
        clock = list(peer.clock)
    # every period's /clock, in order (sim time; how fast it came is the bench's business:
    # bench/bench_graph.py --paced-rate 4 measures the achieved factor and the tick jitter)
    assert [s for s, _ in clock] == [k * 20_000_000 for k in range(601)]
    final = peer.last_status()
    assert final is not None
    v = final.values
    print('paced: node rtf', v['real_time_factor_run'], 'jitter ms p50/p99/max',
          v['tick_jitter_ms.p50'], v['tick_jitter_ms.p99'], v['tick_jitter_ms.max'],
          'overruns', v['tick_overruns'])
    # the node measured its run (the figures themselves are the bench's)
    assert float(v['real_time_factor_run']) > 0.0
    assert float(v['tick_jitter_ms.max']) >= float(v['tick_jitter_ms.p50'])
    # no autopilot published: WARN about the silence
    assert any(s.level == 1 and 'no command for' in s.message for s in peer.statuses)


def test_nan_state_exits_4_with_an_error(nodes: list[NodeProcess], peer: Peer,
                                         held_command: list[float]) -> None:
    # a finite but absurd wind (the wind topic only rejects non-finite values) overflows
    peer.answer = lambda stamp: [(stamp, NAMES, held_command)]
    peer.wind = lambda stamp: [(T.WIND, stamp, (1e200, 0.0, 0.0)),
                               (T.WIND_RATE, stamp, (0.0, 0.0, 0.0))]
    proc = NodeProcess('dynamics_node', lockstep(duration_s=5.0, use_wind_topic=True))
    nodes.append(proc)
    assert proc.wait(HANG_S) == 4, proc.output()
    assert wait_until(lambda: (s := peer.last_status()) is not None and s.level == 2, HANG_S)
    st = peer.last_status()
    assert st is not None and 'NaN' in st.message and 't = 0.000 s' in st.message
    assert peer.n_odom() == 1


def test_bad_parameters_exit_2(nodes: list[NodeProcess]) -> None:
    cases = [({'mode': 'sideways'}, 'parameter mode'),
             ({'scenario': 'no_such_scenario'}, 'parameter scenario')]
    procs = [NodeProcess('dynamics_node', params) for params, _ in cases]   # in parallel
    nodes.extend(procs)
    for proc, (params, match) in zip(procs, cases, strict=True):
        assert proc.wait(HANG_S) == 2, params
        out = proc.output().strip().splitlines()
        assert out and out[-1].startswith('error:') and match in out[-1], out

"""The writer API as the live recorder will use it, and every bad input: clear errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from rosbags.typesys import Stores, get_typestore

from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.reader import read_bag
from terminal_sim_ros.bag.writer import BagWriter, check_output_path
from terminal_sim_ros.cli import main
from terminal_sim_ros.core.errors import TerminalSimError
from terminal_sim_ros.interface import topics as T

KILTED = get_typestore(Stores.ROS2_KILTED)


def odometry_cdr(x: float) -> bytes:
    """An Odometry serialized by rosbags, as raw subscription bytes would arrive."""
    ty = KILTED.types
    msg = ty['nav_msgs/msg/Odometry'](
        header=ty['std_msgs/msg/Header'](
            stamp=ty['builtin_interfaces/msg/Time'](sec=1, nanosec=5), frame_id='runway'),
        child_frame_id='base_link',
        pose=ty['geometry_msgs/msg/PoseWithCovariance'](
            pose=ty['geometry_msgs/msg/Pose'](
                position=ty['geometry_msgs/msg/Point'](x=x, y=0.0, z=1.0),
                orientation=ty['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0)),
            covariance=np.zeros(36)),
        twist=ty['geometry_msgs/msg/TwistWithCovariance'](
            twist=ty['geometry_msgs/msg/Twist'](
                linear=ty['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0),
                angular=ty['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)),
            covariance=np.zeros(36)))
    return bytes(KILTED.serialize_cdr(msg, 'nav_msgs/msg/Odometry'))


def test_raw_messages_keep_their_times_and_sequence(tmp_path: Path) -> None:
    path = tmp_path / 'rec'
    qos = [T.Qos(depth=1000), T.Qos(reliability=T.Reliability.BEST_EFFORT)]
    with BagWriter(path) as bag:
        bag.add_topic('aircraft/odom', 'nav_msgs/msg/Odometry', qos=qos)
        bag.add_topic('/aircraft/odom', 'nav_msgs/msg/Odometry')          # again: no-op
        for k in range(10):
            bag.write('/aircraft/odom', odometry_cdr(float(k)), log_time_ns=1000 + k,
                      publish_time_ns=900 + k, sequence=50 + k)
    with (path / 'rec_0.mcap').open('rb') as f:
        msgs = [m for _, _, m in make_reader(f).iter_messages()]
    with (path / 'rec_0.mcap').open('rb') as f:
        ch = next(iter(make_reader(f).get_summary().channels.values()))
    assert [m.log_time for m in msgs] == list(range(1000, 1010))
    assert [m.publish_time for m in msgs] == list(range(900, 910))
    assert [m.sequence for m in msgs] == list(range(50, 60))
    profiles = yaml.safe_load(ch.metadata['offered_qos_profiles'])
    assert [p['depth'] for p in profiles] == [1000, 100]
    assert [p['reliability'] for p in profiles] == ['reliable', 'best_effort']
    odom = read_bag(path)[T.ODOM]
    np.testing.assert_array_equal(odom['pose.pose.position.x'], np.arange(10.0))
    assert odom.strings['header.frame_id'][0] == 'runway'


def test_topics_with_changing_layouts_are_read(tmp_path: Path) -> None:
    """An external autopilot may publish commands for a few joints only, or none."""
    ty = KILTED.types
    path = tmp_path / 'ext'
    names = [['elevator'], ['elevator', 'throttle'], []]
    with BagWriter(path) as bag:
        bag.add_topic(T.COMMAND, 'sensor_msgs/msg/JointState')
        bag.add_topic(T.MODE, 'std_msgs/msg/String', qos=T.LATCHED_QOS)
        for k, n in enumerate(names):
            msg = ty['sensor_msgs/msg/JointState'](
                header=ty['std_msgs/msg/Header'](
                    stamp=ty['builtin_interfaces/msg/Time'](sec=k, nanosec=0), frame_id=''),
                name=n, position=np.arange(len(n), dtype=float), velocity=np.zeros(0),
                effort=np.zeros(0))
            bag.write(T.COMMAND, bytes(KILTED.serialize_cdr(msg, msg.__msgtype__)), k)
        for k, mode in enumerate(['approach', 'flare']):
            msg = ty['std_msgs/msg/String'](data=mode)
            bag.write(T.MODE, bytes(KILTED.serialize_cdr(msg, msg.__msgtype__)), 10 + k)
    data = read_bag(path)
    cmd = data[T.COMMAND]
    assert cmd.strings['name'] == (('elevator',), ('elevator', 'throttle'), ())
    assert [list(p) for p in cmd['position']] == [[0.0], [0.0, 1.0], []]
    assert data['autoland/mode'].strings['data'] == ('approach', 'flare')


def test_bad_output_paths(tmp_path: Path) -> None:
    (tmp_path / 'taken').mkdir()
    (tmp_path / 'file').write_text('x')
    with pytest.raises(BagError, match='exists already'):
        BagWriter(tmp_path / 'taken')
    with pytest.raises(BagError, match='not a directory'):
        BagWriter(tmp_path / 'file' / 'bag')
    with pytest.raises(BagError, match='not a .mcap file'):
        BagWriter(tmp_path / 'bag.mcap')
    assert check_output_path(tmp_path / 'new' / 'deeper' / 'bag') == \
        tmp_path / 'new' / 'deeper' / 'bag'
    with pytest.raises(BagError, match='chunk_size'):
        BagWriter(tmp_path / 'b0', chunk_size=0)
    assert issubclass(BagError, TerminalSimError)


def test_bad_writes(tmp_path: Path) -> None:
    bag = BagWriter(tmp_path / 'b')
    with pytest.raises(BagError, match='no message definition'):
        bag.add_topic('/map', 'nav_msgs/msg/OccupancyGrid')
    bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock')
    with pytest.raises(BagError, match='already recorded as'):
        bag.add_topic(T.CLOCK, 'std_msgs/msg/String')
    with pytest.raises(BagError, match='not a registered topic'):
        bag.write('/nope', b'', 0)
    with pytest.raises(BagError, match='negative time'):
        bag.write(T.CLOCK, b'\x00\x01\x00\x00' + bytes(8), -1)
    bag.close()
    bag.close()                                  # closing twice is harmless
    with pytest.raises(BagError, match='closed'):
        bag.write(T.CLOCK, b'\x00\x01\x00\x00' + bytes(8), 0)
    assert read_bag(tmp_path / 'b').topics[T.CLOCK].log_time_ns.size == 0


def test_bag_is_finished_when_the_body_raises(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError):
        with BagWriter(tmp_path / 'b') as bag:
            bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock')
            bag.write(T.CLOCK, b'\x00\x01\x00\x00' + bytes(8), 7)
            raise RuntimeError('the node died')
    data = read_bag(tmp_path / 'b')
    assert data.complete and len(data[T.CLOCK]) == 1


def test_bad_inputs_to_the_reader(tmp_path: Path) -> None:
    with pytest.raises(BagError, match='no such bag'):
        read_bag(tmp_path / 'missing')
    (tmp_path / 'empty').mkdir()
    with pytest.raises(BagError, match='no .mcap file'):
        read_bag(tmp_path / 'empty')
    (tmp_path / 'text.mcap').write_text('hello, this is not a bag at all')
    with pytest.raises(BagError, match='not an MCAP'):
        read_bag(tmp_path / 'text.mcap')
    with BagWriter(tmp_path / 'ok') as bag:
        bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock')
    with pytest.raises(BagError, match="no topic 'nope'"):
        read_bag(tmp_path / 'ok')['nope']


def test_a_wrong_type_hash_is_refused(tmp_path: Path) -> None:
    with BagWriter(tmp_path / 'h') as bag:
        bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock',
                      type_hash_rihs01='RIHS01_' + '0' * 64)
        bag.write(T.CLOCK, b'\x00\x01\x00\x00' + bytes(8), 0)
    for path in (tmp_path / 'h', tmp_path / 'h' / 'h_0.mcap'):
        with pytest.raises(BagError, match='does not match'):
            read_bag(path)


def test_cli_bad_bag_path_fails_before_running(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / 'taken').mkdir()
    assert main(['sim', 'calm_no_flare', '--bag', str(tmp_path / 'taken')]) == 2
    err = capsys.readouterr().err
    assert err.startswith('terminal-sim: error: ') and 'exists already' in err
    assert err.count('\n') == 1
    assert main(['sim', 'calm_no_flare', '--bag', str(tmp_path / 'x.mcap')]) == 2
    assert 'not a .mcap file' in capsys.readouterr().err


def test_cli_writes_a_bag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'short'
    assert main(['sim', 'calm_no_flare', '--duration-s', '1', '--bag', str(out)]) == 0
    captured = capsys.readouterr()
    assert 'wrote bag' in captured.err and 'scenario calm_no_flare' in captured.out
    data = read_bag(out)
    assert data.complete
    # one message a control period (20 ms) over 1 s, both ends included
    assert len(data[T.ODOM]) == 51 and len(data[T.CLOCK]) == 51
    assert np.all(np.diff(data[T.CLOCK].log_time_ns) == 20_000_000)


def test_a_closed_bag_without_topics_is_complete(tmp_path: Path) -> None:
    BagWriter(tmp_path / 'none').close()
    data = read_bag(tmp_path / 'none')
    assert data.complete and data.topics == {}

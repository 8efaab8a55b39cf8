"""A bag cut off still reads up to its last complete chunk.

Both ways a recording ends early: the file truncated, and the writer killed before closing.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.messages import MessageEncoder
from terminal_sim_ros.bag.offline import BagInfo
from terminal_sim_ros.bag.reader import history_columns, read_bag
from terminal_sim_ros.bag.writer import BagWriter
from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.interface.stamps import sec_nanosec
from terminal_sim_ros.runner import RunResult

CLOCK_SPEC = (T.TopicSpec(T.CLOCK, 'rosgraph_msgs/msg/Clock', '', 'dynamics'),)


def clock_messages(n: int, dt_ns: int = 5_000_000) -> tuple[np.ndarray, list[bytes]]:
    t = np.arange(n, dtype=np.int64) * dt_ns
    sec, nsec = sec_nanosec(t)
    enc = MessageEncoder(CLOCK_SPEC, (), ())
    return t, enc.encode(T.CLOCK, n, {'clock.sec': sec, 'clock.nanosec': nsec})


def complete_chunk_messages(mcap: Path, cut: int) -> int:
    """Messages in the chunks that lie wholly before byte ``cut`` (chunks are in time order)."""
    with mcap.open('rb') as f:
        reader = make_reader(f)
        chunks = reader.get_summary().chunk_indexes
        done = [c for c in chunks if c.chunk_start_offset + c.chunk_length <= cut]
        if not done:
            return 0
        last = max(c.message_end_time for c in done)
        return sum(1 for _, _, m in reader.iter_messages() if m.log_time <= last)


@pytest.fixture(scope='module')
def clock_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, np.ndarray]:
    path = tmp_path_factory.mktemp('clock') / 'clock'
    t, msgs = clock_messages(4000)
    with BagWriter(path, chunk_size=4096) as bag:
        bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock')
        for k in range(len(t)):
            bag.write(T.CLOCK, msgs[k], int(t[k]))
    return path, t


@pytest.mark.parametrize('where', [0.2, 0.5, 'in the summary'])
def test_truncated_file_reads_its_complete_chunks(clock_bag: tuple[Path, np.ndarray],
                                                  tmp_path: Path, where: float | str) -> None:
    src, t = clock_bag
    mcap = src / 'clock_0.mcap'
    data = mcap.read_bytes()
    cut = len(data) - 60 if isinstance(where, str) else int(len(data) * where)
    out = tmp_path / 'cut'
    out.mkdir()
    (out / 'clock_0.mcap').write_bytes(data[:cut])
    want = complete_chunk_messages(mcap, cut)
    if isinstance(where, str):
        assert want == len(t)
    else:
        assert 0 < want < len(t)
    for path in (out, out / 'clock_0.mcap'):
        bag = read_bag(path)
        # cut in the summary: every message is there (the data section CRC holds), a
        # warning says the file is cut; cut in the data: the bag is incomplete
        assert bag.complete == isinstance(where, str)
        assert any('cut off' in n for n in bag.notes)
        if not isinstance(where, str):
            end_s = t[want - 1] / 1e9
            assert any(f'bag ends at {end_s:.1f} s: cut off' in n for n in bag.missing)
            assert bag.cut_at_s == pytest.approx(end_s)
        clock = bag[T.CLOCK]
        assert len(clock) == want
        np.testing.assert_array_equal(clock.log_time_ns, t[:want])
        np.testing.assert_array_equal(clock.stamp_ns, t[:want])


def test_cut_in_the_file_header_is_an_error(clock_bag: tuple[Path, np.ndarray],
                                            tmp_path: Path) -> None:
    src, _ = clock_bag
    bad = tmp_path / 'head.mcap'
    bad.write_bytes((src / 'clock_0.mcap').read_bytes()[:20])
    with pytest.raises(BagError, match='not an MCAP|nothing complete'):
        read_bag(bad)


WRITER_KILLED = textwrap.dedent('''
    import os, signal, sys
    import numpy as np
    from terminal_sim_ros.bag.writer import BagWriter
    from terminal_sim_ros.interface import topics as T
    sys.path.insert(0, {test_dir!r})
    from test_truncated_bag import clock_messages
    t, msgs = clock_messages(3000)
    bag = BagWriter({path!r}, chunk_size=4096)
    bag.add_topic(T.CLOCK, 'rosgraph_msgs/msg/Clock')
    for k in range(len(t)):
        bag.write(T.CLOCK, msgs[k], int(t[k]))
    os.kill(os.getpid(), signal.SIGKILL)       # no close(), no interpreter shutdown
''')


def test_writer_killed_before_closing(tmp_path: Path) -> None:
    path = tmp_path / 'killed'
    script = WRITER_KILLED.format(test_dir=str(Path(__file__).parent), path=str(path))
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        [str(Path(__file__).resolve().parents[2]), env.get('PYTHONPATH', '')])
    proc = subprocess.run([sys.executable, '-c', script], env=env, capture_output=True,
                          timeout=600)
    assert proc.returncode == -9, proc.stderr.decode()
    assert not (path / 'metadata.yaml').exists()
    bag = read_bag(path)
    assert not bag.complete
    assert any('metadata.yaml' in n for n in bag.notes)
    clock = bag[T.CLOCK]
    t, _ = clock_messages(3000)
    # every chunk but the one in progress made it to the file
    assert 2000 < len(clock) < 3000
    np.testing.assert_array_equal(clock.log_time_ns, t[:len(clock)])
    assert bag.metadata is not None and bag.metadata['version'] == 9   # the record at open


def test_truncated_run_bag_still_gives_the_history(calm_run: RunResult, calm_bag: BagInfo,
                                                   tmp_path: Path) -> None:
    data = calm_bag.mcap_path.read_bytes()
    out = tmp_path / 'calm_cut'
    out.mkdir()
    (out / calm_bag.mcap_path.name).write_bytes(data[:len(data) // 2])
    bag = read_bag(out)
    assert not bag.complete
    got = history_columns(bag)
    n = len(got['time_s'])
    assert 1000 < n < len(calm_run.history.time_s)
    want = calm_run.history.columns()
    for k in ('x_rwy_m', 'theta_rad', 'left_stroke_m', 'wind_x_rwy_mps'):
        np.testing.assert_allclose(got[k], want[k][:n], atol=1e-9, err_msg=k)

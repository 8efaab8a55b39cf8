"""`terminal-sim launch` forwards a signal: every node stops, the bag is closed and reads."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from ros_graph_helpers import HANG_S, wait_until


def _processes_mentioning(text: str) -> list[int]:
    found = []
    for pid in os.listdir('/proc'):
        if not pid.isdigit():
            continue
        try:
            cmd = Path(f'/proc/{pid}/cmdline').read_bytes().replace(b'\0', b' ').decode()
        except OSError:
            continue
        if text in cmd:
            found.append(int(pid))
    return found


def test_sigint_stops_the_graph_and_closes_the_bag(tmp_path: Path) -> None:
    bag = tmp_path / 'flight'
    logs = tmp_path / 'logs'
    launcher = subprocess.Popen(
        [sys.executable, '-m', 'terminal_sim_ros.cli', 'launch', 'crosswind_8mps',
         '--record', str(bag), '--log-dir', str(logs)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        mcap = bag / 'flight_0.mcap'
        # recording under way: chunks reach the file
        assert wait_until(lambda: mcap.exists() and mcap.stat().st_size > 20_000, HANG_S), \
            '\n'.join(p.read_text(errors='replace')[-2000:] for p in logs.glob('*.log'))
        # the launcher, the recorder (its output) and the dynamics node (its summary file)
        assert len(_processes_mentioning(str(tmp_path))) >= 3
        launcher.send_signal(signal.SIGINT)
        out, _ = launcher.communicate(timeout=HANG_S)
    finally:
        if launcher.poll() is None:
            launcher.send_signal(signal.SIGINT)
            try:
                launcher.wait(timeout=60)
            except subprocess.TimeoutExpired:
                launcher.kill()
    assert launcher.returncode == 130, out.decode(errors='replace')
    assert wait_until(lambda: _processes_mentioning(str(tmp_path)) == [], HANG_S), \
        _processes_mentioning(str(tmp_path))
    assert (bag / 'metadata.yaml').is_file()
    from terminal_sim_ros.bag.reader import read_bag, topic_counts
    counts = topic_counts(read_bag(bag))
    assert counts['/aircraft/odom'] > 10 and counts['/clock'] == counts['/aircraft/odom']


def test_nodes_stop_when_the_launcher_is_killed(tmp_path: Path) -> None:
    """SIGKILL of the launcher (no chance to forward anything): the nodes still go."""
    logs = tmp_path / 'logs'
    launcher = subprocess.Popen(
        [sys.executable, '-m', 'terminal_sim_ros.cli', 'launch', 'crosswind_8mps',
         '--log-dir', str(logs)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert wait_until(lambda: len(_processes_mentioning(str(tmp_path))) >= 2, HANG_S)
        time.sleep(1.0)
    finally:
        launcher.kill()
        launcher.wait()
    assert wait_until(lambda: _processes_mentioning(str(tmp_path)) == [], HANG_S), \
        _processes_mentioning(str(tmp_path))


def test_sigint_stops_the_single_process_graph_and_closes_the_bag(tmp_path: Path) -> None:
    """``--single-process``: the nodes run in the launcher (no other process); a SIGINT
    ends the run, the recorder closes a bag that reads, exit code 130."""
    bag = tmp_path / 'flight'
    logs = tmp_path / 'logs'
    launcher = subprocess.Popen(
        [sys.executable, '-m', 'terminal_sim_ros.cli', 'launch', 'crosswind_8mps',
         '--single-process', '--record', str(bag), '--log-dir', str(logs)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        mcap = bag / 'flight_0.mcap'
        assert wait_until(lambda: mcap.exists() and mcap.stat().st_size > 20_000, 90.0)
        assert _processes_mentioning(str(tmp_path)) == [launcher.pid]
        launcher.send_signal(signal.SIGINT)
        out, _ = launcher.communicate(timeout=60)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait()
    assert launcher.returncode == 130, out.decode(errors='replace')
    from terminal_sim_ros.bag.reader import read_bag, topic_counts
    counts = topic_counts(read_bag(bag))
    assert counts['/aircraft/odom'] > 10 and counts['/clock'] == counts['/aircraft/odom']
    assert (logs / 'params.yaml').is_file()

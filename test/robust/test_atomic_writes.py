"""Outputs are written whole or not at all (terminal_sim_ros/io_atomic.py), tested on a real
full disk: a file-size limit (RLIMIT_FSIZE, the write fails with EFBIG) in a child process,
and where the machine allows a private mount namespace, a 64 kB tmpfs (ENOSPC).

Each writer of the product runs in the child against a target that already holds an
earlier version: afterwards the directory holds exactly that earlier file, unchanged (no
partial file, no temporary file), and the error is one line naming the target."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from terminal_sim_ros.io_atomic import WriteError, atomic_open, write_bytes, write_text

ROOT = Path(__file__).resolve().parents[2]
LIMIT_BYTES = 32 * 1024

# each writer, as the child runs it: ``target`` is the file to (re)write
WRITERS = {
    'sim_csv': """
        from terminal_sim_ros.cli import main
        raise SystemExit(main(['sim', 'calm_no_flare', '--csv', str(target)]))
    """,
    'aero_database': """
        from terminal_sim_ros.aerodb.build import write_database
        from terminal_sim_ros.core.aero import load_aero_database
        db = load_aero_database(ROOT / 'config' / 'aircraft' / 'navion_vlm_aero.yaml')
        limit()
        write_database(db, target)
    """,
    'report_png': """
        import numpy as np
        from terminal_sim_ros.analysis.report import _pyplot, _save
        plt = _pyplot()
        fig, ax = plt.subplots(figsize=(12, 9))
        ax.imshow(np.random.default_rng(1).random((400, 400)))
        limit()
        _save(fig, target)
    """,
    'numbers_csv': """
        from terminal_sim_ros.analysis.report import Number, write_numbers
        nums = [Number('f', 'r', f'q{i}', float(i), 'm') for i in range(5000)]
        limit()
        write_numbers(nums, target)
    """,
    'sweep_parquet': """
        import numpy as np, pandas as pd
        from terminal_sim_ros.study.runner import _write
        table = pd.DataFrame({'x': np.random.default_rng(2).random(20000)})
        limit()
        _write(table, target, target.with_name('other.csv'))
    """,
}

CHILD = """
import resource, signal, sys
from pathlib import Path
ROOT = Path({root!r})
target = Path({target!r})
def limit():
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)      # a write past the limit: EFBIG
    resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))
from terminal_sim_ros.cli import main as _cli
try:
{body}
except Exception as err:
    print(f'{{type(err).__name__}}: {{err}}', file=sys.stderr)
    raise SystemExit(3)
"""


def _run_child(kind: str, target: Path, limit: int, wrap: list[str] | None = None,
               limit_at_start: bool = False) -> subprocess.CompletedProcess[str]:
    body = textwrap.indent(textwrap.dedent(WRITERS[kind]), '    ')
    if limit_at_start:
        body = '    limit()\n' + body
    script = CHILD.format(root=str(ROOT), target=str(target), limit=limit, body=body)
    env = {**os.environ, 'PYTHONPATH': str(ROOT)}
    return subprocess.run([*(wrap or []), sys.executable, '-c', script], env=env,
                          capture_output=True, text=True, timeout=240, check=False)


def _earlier(target: Path) -> bytes:
    old = b'an earlier version\n'
    target.write_bytes(old)
    return old


@pytest.mark.parametrize('kind', list(WRITERS))
def test_file_size_limit_leaves_the_earlier_file(tmp_path: Path, kind: str) -> None:
    target = tmp_path / {'sim_csv': 'out.csv', 'aero_database': 'db.yaml',
                         'report_png': 'fig.png', 'numbers_csv': 'numbers.csv',
                         'sweep_parquet': 'results.parquet'}[kind]
    old = _earlier(target)
    proc = _run_child(kind, target, LIMIT_BYTES, limit_at_start=kind == 'sim_csv')
    err = proc.stderr.strip().splitlines()
    assert proc.returncode in (2, 3), proc.stderr
    assert err and err[-1].endswith(f'cannot write {target}: File too large'), proc.stderr
    if kind == 'sim_csv':
        assert err == [f'terminal-sim: error: cannot write {target}: File too large']
    assert sorted(p.name for p in tmp_path.iterdir()) == [target.name]
    assert target.read_bytes() == old


def _tmpfs_wrap(mount_dir: Path) -> list[str] | None:
    """A command prefix running the child in a private mount namespace with a 64 kB tmpfs
    on ``mount_dir``, or None where the machine does not allow it (not root, no unshare)."""
    if shutil.which('unshare') is None or os.geteuid() != 0:
        return None
    probe = subprocess.run(['unshare', '-m', 'sh', '-c',
                            f'mount -t tmpfs -o size=64k tmpfs {mount_dir}'],
                           capture_output=True, check=False)
    if probe.returncode != 0:
        return None
    shell = (f'mount -t tmpfs -o size=64k tmpfs {mount_dir} && printf "an earlier version\\n" '
             f'> {mount_dir}/out.csv && "$0" "$@"; rc=$?; ls -A {mount_dir}; '
             f'cat {mount_dir}/out.csv; exit $rc')
    return ['unshare', '-m', 'sh', '-c', shell]


def test_full_disk_leaves_the_earlier_file(tmp_path: Path) -> None:
    """A real ENOSPC: the run's CSV (about 2 MB) on a 64 kB tmpfs."""
    wrap = _tmpfs_wrap(tmp_path)
    if wrap is None:
        pytest.skip('no private mount namespace with a tmpfs here')
    target = tmp_path / 'out.csv'
    proc = _run_child('sim_csv', target, 2**40, wrap=wrap)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        f'terminal-sim: error: cannot write {target}: No space left on device']
    assert proc.stdout.splitlines()[-2:] == ['out.csv', 'an earlier version']


def test_helpers_replace_whole_and_keep_mode(tmp_path: Path) -> None:
    target = tmp_path / 'a.json'
    write_text(target, '{"a": 1}\n')
    assert target.read_text() == '{"a": 1}\n'
    umask = os.umask(0o022)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask
    write_bytes(target, b'{}')
    assert target.read_bytes() == b'{}'
    with pytest.raises(KeyError), atomic_open(target) as f:
        f.write('half')
        raise KeyError('interrupted half way')
    assert target.read_bytes() == b'{}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ['a.json']


def test_unwritable_directory_names_the_file(tmp_path: Path) -> None:
    target = tmp_path / 'missing' / 'out.csv'
    with pytest.raises(WriteError, match=f'^cannot write {target}: No such file or directory$'):
        write_text(target, 'x')

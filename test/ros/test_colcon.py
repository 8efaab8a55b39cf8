"""`colcon build` installs the package so that ament_index (and so `ros2 run`) finds it.

colcon-core and colcon-ros come from the Python registry (requirements-dev.txt). The test
builds a copy of the package in a temporary workspace, then resolves executables exactly as
``ros2 run terminal_sim_ros <exe>`` does (``get_package_prefix(pkg)/lib/pkg/exe``) and runs
them. It lives with the DDS tests because the node executable it starts creates a DDS
participant.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = 'terminal_sim_ros'
COPY = ('package.xml', 'setup.py', 'setup.cfg', 'resource', PACKAGE, 'config', 'launch',
        'LICENSE', 'README.md')


def _colcon() -> str:
    exe = Path(sys.executable).parent / 'colcon'
    if not exe.is_file():
        pytest.fail('colcon is not installed in this environment (requirements-dev.txt)')
    return str(exe)


@pytest.fixture(scope='module')
def workspace(tmp_path_factory: pytest.TempPathFactory) -> Path:
    ws = tmp_path_factory.mktemp('colcon_ws')
    src = ws / 'src' / PACKAGE
    src.mkdir(parents=True)
    ignore = shutil.ignore_patterns('__pycache__', '*.nbi', '*.nbc', '*.egg-info')
    for name in COPY:
        p = REPO / name
        if p.is_dir():
            shutil.copytree(p, src / name, ignore=ignore)
        else:
            shutil.copy2(p, src / name)
    env = dict(os.environ)
    res = subprocess.run([_colcon(), 'build', '--base-paths', 'src'], cwd=ws, env=env,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    return ws


def _env(ws: Path) -> dict[str, str]:
    install = ws / 'install' / PACKAGE
    site = next((install / 'lib').glob('python3*/site-packages'))
    env = dict(os.environ)
    env['AMENT_PREFIX_PATH'] = os.pathsep.join([str(install), sys.prefix])
    env['PYTHONPATH'] = os.pathsep.join([str(site), env.get('PYTHONPATH', '')])
    return env


def test_ament_index_finds_the_package_and_its_executables(workspace: Path) -> None:
    code = (
        'from ament_index_python.packages import get_package_prefix, '
        'get_package_share_directory\n'
        'import os, sys\n'
        f'prefix = get_package_prefix("{PACKAGE}")\n'
        f'share = get_package_share_directory("{PACKAGE}")\n'
        f'exes = sorted(os.listdir(os.path.join(prefix, "lib", "{PACKAGE}")))\n'
        'print(prefix); print(share); print(" ".join(exes))\n'
        'print(os.path.isfile(os.path.join(share, "launch", "landing.launch.py")))\n'
        'print(os.path.isfile(os.path.join(share, "config", "ros", "dynamics.yaml")))\n')
    res = subprocess.run([sys.executable, '-c', code], env=_env(workspace),
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    prefix, share, exes, launch, params = res.stdout.strip().splitlines()
    assert Path(prefix) == workspace / 'install' / PACKAGE
    assert Path(share) == workspace / 'install' / PACKAGE / 'share' / PACKAGE
    for exe in ('dynamics_node', 'wind_node', 'autoland_node', 'recorder_node',
                'replay_node', 'terminal-sim'):
        assert exe in exes.split(), exes
    assert launch == 'True' and params == 'True'


def _ros2_run(ws: Path, exe: str, *args: str) -> subprocess.CompletedProcess[str]:
    """What `ros2 run terminal_sim_ros EXE ARGS` does: find lib/<pkg>/<exe> and run it."""
    path = ws / 'install' / PACKAGE / 'lib' / PACKAGE / exe
    assert os.access(path, os.X_OK), path
    return subprocess.run([str(path), *args], env=_env(ws), capture_output=True, text=True,
                          timeout=600, cwd=ws)


def test_installed_cli_runs_from_the_install_space(workspace: Path) -> None:
    res = _ros2_run(workspace, 'terminal-sim', 'sim', 'calm_no_flare', '--duration-s', '1',
                    '--json')
    assert res.returncode == 0, res.stderr
    assert '"sim_time_s"' in res.stdout


def test_the_install_space_serves_code_and_data(workspace: Path) -> None:
    code = ('import terminal_sim_ros\n'
            'from terminal_sim_ros.core.aircraft import config_dirs\n'
            'print(terminal_sim_ros.__file__); print(config_dirs()[0])\n')
    res = subprocess.run([sys.executable, '-c', code], env=_env(workspace),
                         capture_output=True, text=True, timeout=600, cwd=workspace)
    assert res.returncode == 0, res.stderr
    module, config = res.stdout.strip().splitlines()
    install = workspace / 'install' / PACKAGE
    assert install in Path(module).parents
    assert install in Path(config).parents and Path(config).name == 'config'


def test_installed_node_rejects_a_bad_parameter_in_one_line(workspace: Path) -> None:
    res = _ros2_run(workspace, 'dynamics_node', '--ros-args', '-p', 'mode:=sideways')
    assert res.returncode == 2, res.stdout + res.stderr
    lines = [ln for ln in res.stderr.strip().splitlines() if ln.strip()]
    assert lines and 'mode' in lines[-1] and 'Traceback' not in res.stderr

"""What a short command loads: ``terminal-sim sim`` as a program imports neither scipy.optimize
(the trim's fallback solver) nor scipy.linalg (numba's BLAS check is served by the BLAS
module alone), and the BLAS module so loaded still serves numba's BLAS calls and a later
full ``import scipy.linalg``."""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

from terminal_sim_ros.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _python(code: str, tmp_path: Path) -> str:
    env = {**os.environ, 'PYTHONPATH': str(ROOT), 'TERMINAL_SIM_CACHE_DIR': str(tmp_path)}
    done = subprocess.run([sys.executable, '-c', textwrap.dedent(code)], env=env, cwd=ROOT,
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip().splitlines()[-1]


def test_sim_as_a_program_imports_no_scipy_solver_or_linalg(tmp_path: Path) -> None:
    out = _python("""
        import json, sys
        sys.argv = ['terminal-sim', 'sim', 'crosswind_8mps', '--json']
        from terminal_sim_ros import cli
        code = cli.main()
        print(json.dumps([code, sorted(m for m in sys.modules if m.startswith('scipy.'))]))
    """, tmp_path)
    code, scipy_modules = json.loads(out)
    assert code == 0
    assert 'scipy.linalg.cython_blas' in scipy_modules
    assert not [m for m in scipy_modules if m.startswith(('scipy.optimize', 'scipy.linalg.'))
                and m != 'scipy.linalg.cython_blas']
    assert 'scipy.linalg' not in scipy_modules


def test_a_trimmed_start_through_the_library_imports_no_scipy_linalg(tmp_path: Path) -> None:
    out = _python("""
        import json, sys
        from terminal_sim_ros.scenario import initial_condition, load_scenario
        initial_condition(load_scenario('crosswind_8mps'))
        print(json.dumps(['scipy.linalg' in sys.modules, 'scipy.optimize' in sys.modules]))
    """, tmp_path)
    assert json.loads(out) == [False, False]


def test_the_preloaded_blas_serves_numba_and_scipy_linalg(tmp_path: Path) -> None:
    out = _python("""
        import json, sys
        import numpy as np
        from numba import njit
        from terminal_sim_ros.blas import preload_blas_capsules
        preload_blas_capsules()

        @njit
        def dot(a, b):
            return np.dot(a, b)

        a = np.arange(12.0).reshape(3, 4)
        b = np.arange(8.0).reshape(4, 2)
        same_dot = bool(np.array_equal(dot(a, b), a @ b))
        linalg_before = 'scipy.linalg' in sys.modules
        import scipy.linalg
        from scipy.optimize import least_squares
        x = scipy.linalg.solve(np.array([[2.0, 1.0], [1.0, 3.0]]), np.array([3.0, 5.0]))
        fit = least_squares(lambda z: z - 2.0, np.zeros(1)).x
        print(json.dumps([same_dot, linalg_before, x.tolist(), fit.tolist()]))
    """, tmp_path)
    same_dot, linalg_before, x, fit = json.loads(out)
    assert same_dot and not linalg_before
    assert max(abs(x[0] - 0.8), abs(x[1] - 1.4)) < 1e-12
    assert abs(fit[0] - 2.0) < 1e-9


def test_main_called_in_process_leaves_the_collector_on() -> None:
    """The collector is only switched off when ``terminal-sim`` runs as the program."""
    assert gc.isenabled()
    assert main(['trim', '--aircraft', 'navion', '--airspeed-mps', '40', '--gamma-deg', '0',
                 '--altitude-m', '300', '--json']) == 0
    assert gc.isenabled()

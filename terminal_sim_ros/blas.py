"""BLAS on one thread (threadpoolctl), where linear algebra runs while other processes share
the machine's cores: the lattice build's workers, and a sweep run in this process; and the
BLAS module numba checks for, loaded without the rest of scipy.linalg.

A multithreaded OpenBLAS gains nothing on the project's matrices (12 x 12 systems a
landing case, a few hundred unknowns a lattice solve) and its idle threads spin, competing
with the work for the cores (the lattice build took 66 s on one process instead of 23 s).
Do not call it in a forked process that has not started BLAS threads (a forked Dask
worker): there the limit itself makes OpenBLAS start its threads, which then spin (0.2 s
of CPU in half a second, measured); such a process left alone starts none for small
systems (:func:`terminal_sim_ros.study.runner.local_cluster`).
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import os
import sys
from typing import Any


def one_blas_thread() -> Any:
    """Limit the BLAS thread pools loaded in this process to one thread.

    Returns the limiter: used as a context manager it restores the pools on exit; called
    alone, the limit stays for the rest of the process."""
    from threadpoolctl import threadpool_limits
    return threadpool_limits(1)


def preload_blas_capsules() -> None:
    """Load scipy's BLAS function-pointer module for numba without the rest of scipy.linalg.

    At its first compile or load of cached compiled code, numba checks for BLAS by importing
    ``scipy.linalg.cython_blas`` (``numba.np.arraymath``); as a dotted import that runs
    ``scipy.linalg/__init__``, which imports all of scipy.linalg and scipy's array-API
    layer, a large share of a short command's start-up. The extension module itself needs
    none of that: loaded from its file under its full name, it is in ``sys.modules`` when
    numba asks, and a later ``import scipy.linalg`` runs as usual and finds it there (only
    the attribute ``scipy.linalg.cython_blas`` is then not set; ``importlib.import_module``
    and ``import ... as`` give the module). Does nothing when scipy.linalg is already
    imported, and leaves the normal import path to work should anything fail.
    """
    name = 'scipy.linalg.cython_blas'
    if 'scipy.linalg' in sys.modules or name in sys.modules:
        return
    try:
        import scipy
        found = importlib.machinery.PathFinder.find_spec(
            'cython_blas', [os.path.join(p, 'linalg') for p in scipy.__path__])
        if found is None or not isinstance(found.loader, importlib.machinery.ExtensionFileLoader):
            return
        spec = importlib.util.spec_from_file_location(name, found.origin)
        if spec is None or spec.loader is None:
            return
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    except (ImportError, OSError, SystemError):
        sys.modules.pop(name, None)

"""BLAS on one thread (threadpoolctl), where linear algebra runs while other processes share
the machine's cores: the lattice build's workers, and a sweep run in this process.

A multithreaded OpenBLAS gains nothing on the project's matrices (12 x 12 systems a
landing case, a few hundred unknowns a lattice solve) and its idle threads spin, competing
with the work for the cores (the lattice build took 66 s on one process instead of 23 s).
Do not call it in a forked process that has not started BLAS threads (a forked Dask
worker): there the limit itself makes OpenBLAS start its threads, which then spin (0.2 s
of CPU in half a second, measured); such a process left alone starts none for small
systems (:func:`terminal_sim_ros.study.runner.local_cluster`).
"""

from __future__ import annotations

from typing import Any


def one_blas_thread() -> Any:
    """Limit the BLAS thread pools loaded in this process to one thread.

    Returns the limiter: used as a context manager it restores the pools on exit; called
    alone, the limit stays for the rest of the process."""
    from threadpoolctl import threadpool_limits
    return threadpool_limits(1)

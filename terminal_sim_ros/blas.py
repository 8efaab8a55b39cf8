"""BLAS on one thread (threadpoolctl), for the parts of the project that run several
processes on the machine's cores.

The model's and the lattice's linear algebra is small (2 x 2 and 12 x 12 systems a landing
case, a few hundred unknowns a lattice solve): a multithreaded OpenBLAS gains nothing on
them, and after each call its idle threads spin and compete with the work of the process
and of its siblings for the cores (measured: a forked Dask worker ran a sweep's landings
40-90 % slower, the lattice build took 66 s on one process instead of 23 s).
"""

from __future__ import annotations

from typing import Any


def one_blas_thread() -> Any:
    """Limit the BLAS thread pools loaded in this process to one thread.

    Returns the limiter: used as a context manager it restores the pools on exit; called
    alone, the limit stays for the rest of the process."""
    from threadpoolctl import threadpool_limits
    return threadpool_limits(1)

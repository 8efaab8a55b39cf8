"""terminal_sim_ros.core.

``HOT_PATH``: compiler options of the compiled hot path (the model, its tables and the
integrator).

They compile without the numba runtime's reference counting (``_nrt=False``, the option
numba's own allocation-free helpers use): these functions only read and write arrays their
callers own and never allocate, so the counts would only cost. With counts, every compiled
call pays an atomic increment and decrement per array argument and per array view, and a
step makes some thirty calls of three to fourteen arrays each (measured: a fifth of the
model's time, a third of the step's). A function compiled so cannot create arrays (numba
refuses to compile one that does), so allocation stays with the callers
(:class:`~terminal_sim_ros.core.simulation.Simulation`, the runner), as it should anyway.

They also let the compiler contract a multiply and an add into one fused multiply-add,
divide by multiplying with a reciprocal, and ignore the sign of zero (LLVM's ``contract``,
``arcp`` and ``nsz`` flags): results move by an ulp or so, the same on every run, and a
landing to a stop costs about 9 % less (``bench/bench_step.py``, ``bench/bench_sweep.py``).
NaN and infinity keep their meaning (no ``nnan``, ``ninf``: the NaN guards of the step and
the actuators compare a value with itself), and sums keep their order (no ``reassoc``).

Importing the package loads scipy's BLAS module for numba's BLAS check on its own
(:func:`~terminal_sim_ros.blas.preload_blas_capsules`), before any compiled code is loaded,
so that a process that only runs the model never imports the rest of scipy.linalg.
"""

from __future__ import annotations

from typing import Any

from terminal_sim_ros.blas import preload_blas_capsules

preload_blas_capsules()

HOT_PATH: dict[str, Any] = {'cache': True, 'error_model': 'numpy', '_nrt': False,
                            'fastmath': {'contract', 'arcp', 'nsz'}}

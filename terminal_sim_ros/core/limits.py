"""Bounds on the inputs that would otherwise blow up time or memory, in one place.

Each bound is generous against what a landing study needs and far below what the machine
gives: a value past one is a mistake (a unit slip, a missing minus, a fuzzed file), refused
with a :class:`~terminal_sim_ros.core.errors.ConfigError` that states the figure and the
limit before anything is allocated or integrated. The data-file readers use the figures as
``min_value``/``max_value``; :func:`check_history` is called by the runner before it sizes
the history buffer.
"""

from __future__ import annotations

from terminal_sim_ros.core.errors import ConfigError

MIN_DT_S = 1.0e-4
MAX_DT_S = 0.05
MAX_DURATION_S = 3600.0
"""Integration step and simulated time of a run (a scenario's run.dt_s and run.duration_s,
the command line's --dt-s and --duration-s): the contact dynamics need 50 ms or less, and
below 0.1 ms a landing is millions of steps for nothing."""

MAX_HISTORY_BYTES = 2 * 1024 ** 3
"""Largest history buffer of one run (2 GiB): 1.8 million steps of the Navion's 146 columns,
2.5 hours of flight at the default 200 Hz step (a landing is 60-90 s)."""

MAX_POSITION_M = 100_000.0
"""Largest distance of a start from the runway threshold along or across it (100 km; an
approach starts a few km out)."""

MIN_MASS_KG = 0.1
MAX_MASS_KG = 1.0e6
"""Mass of an aircraft: from a model airplane to beyond the largest transport (A380, 575 t).
Below, a trim divides by almost nothing: at 1e-300 kg its residuals are infinite."""

MIN_INERTIA_KGM2 = 1.0e-4
MAX_INERTIA_KGM2 = 1.0e9
"""Principal moments of inertia (the NESC brick check case has 2.6e-3 kg m^2, a transport
about 1e8)."""

MAX_SWEEP_CASES = 100_000
"""Most cases of one sweep (grid or Monte Carlo): a result row each, a landing each. A
landing is a second or so of one core, so this many are a day of a two-core machine; a
1000 x 1000 grid (a million cases, gigabytes of case dicts and Dask tasks to plan) is a
slip, refused from the spec's sizes before a case is made."""

MAX_WORKERS = 256
"""Most worker processes a command starts on this machine (a sweep's local cluster, the
lattice build's pool): each is a Python interpreter of some 100-200 MB."""

MAX_RUNWAY_LENGTH_M = 20_000.0
MAX_RUNWAY_WIDTH_M = 500.0
"""Runway size (the longest paved runway is 5.5 km long, the widest 300 ft)."""


def _gib(n_bytes: float) -> str:
    return f'{n_bytes / 1024 ** 3:.3g} GiB'


def check_history(source: str, rows: int, columns: int) -> None:
    """Refuse a run whose ``rows`` x ``columns`` history of float64 would exceed
    :data:`MAX_HISTORY_BYTES`; ``source`` is the scenario file named in the error."""
    n_bytes = float(rows) * float(columns) * 8.0
    if n_bytes > MAX_HISTORY_BYTES:
        raise ConfigError(source, 'run', f'a history of {rows:.3g} steps x {columns} columns = '
                          f'{_gib(n_bytes)} exceeds the {_gib(MAX_HISTORY_BYTES)} limit: shorten '
                          'duration_s or raise dt_s')


def check_sweep_cases(source: str, key: str, cases: int) -> None:
    """Refuse a sweep of more than :data:`MAX_SWEEP_CASES` cases."""
    if cases > MAX_SWEEP_CASES:
        raise ConfigError(source, key, f'{cases:,} cases exceed the {MAX_SWEEP_CASES:,} a '
                          'sweep may have')

"""PNG plots of a run from its named columns (matplotlib, Agg back end, no display).

The same columns as :func:`terminal_sim_ros.analysis.metrics.analyze` reads, so a bag and
its offline run draw the same figures.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.io_atomic import write_with

Columns = Mapping[str, npt.NDArray[Any]]


def write_plots(columns: Columns, leg_names: Sequence[str], point_names: Sequence[str],
                out_dir: str | os.PathLike[str]) -> list[Path]:
    """Write ``trajectory.png``, ``attitude.png``, ``gear_vertical.png`` and
    ``clearance.png`` into ``out_dir`` (created if needed); returns the paths written.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    c = {k: np.asarray(v, dtype=np.float64) for k, v in columns.items()}
    t, x = c['time_s'], c['x_rwy_m']
    written = []

    def save(fig: Any, name: str) -> None:
        path = out / name
        fig.tight_layout()
        write_with(path, lambda tmp: fig.savefig(tmp, dpi=100))
        plt.close(fig)
        written.append(path)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a1.plot(x, -c['z_rwy_m'])
    a1.set_ylabel('CG height above runway (m)')
    a2.plot(x, c['y_rwy_m'])
    a2.set_ylabel('y, right of centerline (m)')
    a2.set_xlabel('x along runway (m)')
    for a in (a1, a2):
        a.grid(True)
    save(fig, 'trajectory.png')

    fig, ax = plt.subplots(figsize=(9, 4))
    gamma = np.arctan2(-c['vz_rwy_mps'], np.hypot(c['vx_rwy_mps'], c['vy_rwy_mps']))
    for name, v in (('pitch', c['theta_rad']), ('alpha', c['alpha_rad']),
                    ('flight path', gamma)):
        ax.plot(x, np.degrees(v), label=name)
    ax.set_xlabel('x along runway (m)')
    ax.set_ylabel('deg')
    ax.legend()
    ax.grid(True)
    save(fig, 'attitude.png')

    fig, ax = plt.subplots(figsize=(9, 4))
    for leg in leg_names:
        ax.plot(t, c[f'{leg}_force_vertical_n'], label=leg)
    ax.set_xlabel('time (s)')
    ax.set_ylabel('vertical ground force (N)')
    ax.legend()
    ax.grid(True)
    save(fig, 'gear_vertical.png')

    fig, ax = plt.subplots(figsize=(9, 4))
    for pt in point_names:
        ax.plot(t, c[f'{pt}_clearance_m'], label=pt)
    ax.axhline(0.0, color='k', lw=0.8)
    ax.set_xlabel('time (s)')
    ax.set_ylabel('clearance above runway (m)')
    ax.legend()
    ax.grid(True)
    save(fig, 'clearance.png')
    return written

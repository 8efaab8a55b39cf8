"""The figures of the reference work, from our runs (``terminal-sim report``).

:func:`write_report` runs the offline cases the figures need and draws them (matplotlib,
Agg back end) into one directory, with ``numbers.csv``, the key numbers of every figure:

- ``ground_effect.png``: calm air, no flare, controls fixed from the -1 deg trimmed approach
  (``calm_no_flare`` and ``calm_no_flare_no_ground_effect``): CG height, pitch, flight-path
  angle (ground-relative, ``atan2(-vz, hypot(vx, vy))``) and angle of attack against the
  distance along the runway, solid with and dashed without ground effect, each run to 1 s
  after its touchdown, the touchdown marked;
- ``crosswind_8mps.png``: the 8 m/s crosswind autoland (``crosswind_8mps``): the CG over the
  runway in plan view (edges, centerline, threshold) with the touchdown and stop points,
  and roll, sideslip and heading against time with the pilot's mode changes;
- ``sweep_clearance.png`` and ``sweep_lateral_load.png``: contour maps of the minimum
  wingtip clearance and of the maximum lateral gear load over approach speed and crosswind
  from a grid sweep's results table (``terminal-sim sweep ... --out DIR``), the grid points
  shown, failed cases and the worst case marked.

Touchdown numbers are the run summary's (``terminal-sim sim``: events located inside the
step); angles at touchdown that the summary lacks (angle of attack, sideslip) are the
history interpolated to that instant.

The lateral gear loads are compared with the side-load condition of 14 CFR 23.485 (pre
Amendment 23-64): level attitude, mains only, 1.33 W of
vertical reaction shared by the mains, a side load of 0.5 W inboard on one main gear and
0.33 W outboard on the other (:func:`side_load_condition`). W is the weight of the sweep's
base airplane (mass times standard gravity).
"""

from __future__ import annotations

import csv
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core.errors import TerminalSimError
from terminal_sim_ros.core.units import G0_MPS2
from terminal_sim_ros.io_atomic import atomic_open, write_with

if TYPE_CHECKING:
    import pandas as pd

    from terminal_sim_ros.runner import RunResult

Arr = npt.NDArray[np.float64]

GE_SCENARIOS = ('calm_no_flare', 'calm_no_flare_no_ground_effect')
CROSSWIND_SCENARIO = 'crosswind_8mps'
SWEEP_SPEC = 'wingtip_clearance'
NUMBERS_NAME = 'numbers.csv'
AFTER_TOUCHDOWN_S = 1.0
"""How long after its touchdown a run of the ground-effect figure is drawn (s)."""
NUMBER_COLUMNS = ('figure', 'run', 'quantity', 'value', 'unit')


class ReportError(TerminalSimError):
    """The report cannot be made: no or a bad sweep results directory."""


@dataclass(frozen=True, slots=True)
class Number:
    """One row of ``numbers.csv``: a key number of a figure."""

    figure: str
    run: str
    quantity: str
    value: float | str
    unit: str


@dataclass(frozen=True, slots=True)
class SweepGrid:
    """A grid sweep's results as 2-D arrays, rows crosswind, columns approach speed.

    Attributes:
        speeds_mps: approach speeds (m/s), ascending.
        crosswinds_mps: crosswinds (m/s), ascending.
        clearance_m: minimum wingtip clearance (m); NaN where failed or not run.
        lateral_n: maximum lateral gear load (N); NaN where failed or not run.
        failed: the case failed.
        missing: the table has no row for the case.
    """

    speeds_mps: Arr
    crosswinds_mps: Arr
    clearance_m: Arr
    lateral_n: Arr
    failed: npt.NDArray[np.bool_]
    missing: npt.NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class Report:
    """What :func:`write_report` wrote and found.

    Attributes:
        files: every file written (figures, then ``numbers.csv``).
        numbers: the rows of ``numbers.csv``.
        summary: a few lines for the terminal.
        sweep_dir: the sweep results directory the maps were drawn from.
    """

    files: tuple[Path, ...]
    numbers: tuple[Number, ...]
    summary: tuple[str, ...]
    sweep_dir: Path


def side_load_condition(weight_n: float) -> dict[str, float]:
    """The 14 CFR 23.485 side-load condition for a weight ``weight_n`` (N).

    Returns ``inboard_n`` (0.5 W on one main gear), ``outboard_n`` (0.33 W on the other)
    and ``vertical_per_main_n`` (1.33 W shared equally by the two mains).
    """
    return {'inboard_n': 0.5 * weight_n, 'outboard_n': 0.33 * weight_n,
            'vertical_per_main_n': 1.33 * weight_n / 2.0}


# --- runs ------------------------------------------------------------------------------------
def _run(name: str, dt_s: float | None) -> RunResult:
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    return run_scenario(load_scenario(name), dt_s=dt_s)


def _interp(t: float, result: RunResult, column: str) -> float:
    cols = result.history.columns()
    return float(np.interp(t, cols['time_s'], cols[column]))


def _flight_path_rad(cols: dict[str, Arr]) -> Arr:
    return np.arctan2(-cols['vz_rwy_mps'], np.hypot(cols['vx_rwy_mps'], cols['vy_rwy_mps']))


def _touchdown(result: RunResult) -> dict[str, Any]:
    td = result.summary.to_dict()['touchdown']
    if td is None:
        raise ReportError(f'{result.scenario.name}: no touchdown in '
                          f'{result.summary.sim_time_s:.1f} s, nothing to mark')
    return dict(td)


# --- figures ---------------------------------------------------------------------------------
def _pyplot() -> Any:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _save(fig: Any, path: Path) -> Path:
    plt = _pyplot()
    fig.tight_layout()
    write_with(path, lambda tmp: fig.savefig(tmp, dpi=110))
    plt.close(fig)
    return path


def ground_effect_figure(with_ge: RunResult, without_ge: RunResult, path: Path) -> Path:
    """Height, pitch, flight path and angle of attack against distance, solid with and
    dashed without ground effect, to 1 s after each touchdown (marked)."""
    plt = _pyplot()
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for result, style, label in ((with_ge, '-', 'with ground effect'),
                                 (without_ge, '--', 'without ground effect')):
        cols = result.history.columns()
        td = _touchdown(result)
        keep = cols['time_s'] <= td['time_s'] + AFTER_TOUCHDOWN_S
        x = cols['x_rwy_m'][keep]
        series = (-cols['z_rwy_m'][keep], np.degrees(cols['theta_rad'][keep]),
                  np.degrees(_flight_path_rad(cols)[keep]),
                  np.degrees(cols['alpha_rad'][keep]))
        at_td = (_interp(td['time_s'], result, 'height_cg_m'), td['pitch_deg'],
                 td['flight_path_deg'], math.degrees(_interp(td['time_s'], result,
                                                             'alpha_rad')))
        for k, (ax, v, v_td) in enumerate(zip(axes, series, at_td)):
            line, = ax.plot(x, v, style, color='C0' if style == '-' else 'C1',
                            label=label if k == 0 else None)
            ax.plot([td['x_m']], [v_td], 'o', color=line.get_color(), ms=7,
                    label=(f'touchdown {label.split()[0]} GE: {td["time_s"]:.2f} s, '
                           f'x {td["x_m"]:.0f} m' if k == 0 else None))
    for ax in axes:
        ax.axvline(0.0, color='0.5', lw=0.8)
        ax.grid(True)
    axes[0].set_ylabel('CG height above runway (m)')
    axes[1].set_ylabel('pitch angle (deg)')
    axes[2].set_ylabel('flight-path angle (deg)')
    axes[3].set_ylabel('angle of attack (deg)')
    axes[3].set_xlabel('distance along the runway from the threshold (m)')
    axes[0].legend(loc='upper right', fontsize=8)
    axes[0].set_title('Calm air, no flare, controls fixed from a -1 deg trimmed approach '
                      '(32 m/s, 30 deg flap)\nsolid: with ground effect, dashed: without; '
                      f'to {AFTER_TOUCHDOWN_S:g} s after touchdown (o)', fontsize=10)
    return _save(fig, path)


def crosswind_figure(result: RunResult, path: Path) -> Path:
    """Plan view of the CG over the runway and roll, sideslip and heading against time."""
    plt = _pyplot()
    from matplotlib import transforms
    cols = result.history.columns()
    s = result.summary.to_dict()
    td = _touchdown(result)
    rwy = result.scenario.runway
    t, x, y = cols['time_s'], cols['x_rwy_m'], cols['y_rwy_m']
    fig, axes = plt.subplots(4, 1, figsize=(10, 11),
                             gridspec_kw={'height_ratios': (1.4, 1, 1, 1)})
    ax = axes[0]
    half = rwy.width_m / 2.0
    ax.fill_between([0.0, rwy.length_m], -half, half, color='0.92', label='runway')
    ax.plot([0.0, rwy.length_m], [half, half], 'k-', lw=1.0)
    ax.plot([0.0, rwy.length_m], [-half, -half], 'k-', lw=1.0)
    ax.plot([0.0, rwy.length_m], [0.0, 0.0], 'k--', lw=0.8, label='centerline')
    ax.plot([0.0, 0.0], [-half, half], 'k-', lw=2.0)
    ax.plot(x, y, 'C0-', label='CG')
    ax.plot([td['x_m']], [td['y_m']], 'r*', ms=13,
            label=f'touchdown {td["time_s"]:.2f} s: x {td["x_m"]:.0f} m, y {td["y_m"]:.2f} m')
    if s['stopped']:
        ax.plot([x[-1]], [y[-1]], 'ks', ms=7, label=f'stopped, x {x[-1]:.0f} m')
    ax.set_xlim(min(x[0], 0.0) - 20.0, max(x[-1], td['x_m']) + 80.0)
    ax.set_ylim(half + 3.0, -half - 3.0)          # plan view: right of the centerline down
    ax.set_xlabel('x along the runway from the threshold (m)')
    ax.set_ylabel('y right of centerline (m)')
    ax.legend(loc='lower right', fontsize=8, ncol=2)
    ax.set_title('8 m/s crosswind from the left, wing-low autoland to a stop: CG over the '
                 'runway (plan view)', fontsize=10)
    ax.grid(True)
    modes = s.get('pilot_modes') or []
    series = (('roll angle (deg)', np.degrees(cols['phi_rad'])),
              ('sideslip angle (deg)', np.degrees(cols['beta_rad'])),
              ('heading (deg)', np.degrees(cols['psi_rad'])))
    for k, (label, v) in enumerate(series):
        a = axes[k + 1]
        if k:
            a.sharex(axes[1])
        a.plot(t, v, 'C0-')
        for n, m in enumerate(modes[1:]):
            a.axvline(m['time_s'], color='C2', lw=0.9, ls=':',
                      label='pilot mode change' if k == 0 and n == 0 else None)
        a.axvline(td['time_s'], color='r', lw=1.0, ls='--',
                  label=f'touchdown ({" > ".join(td["order"])})' if k == 0 else None)
        a.set_ylabel(label)
        a.grid(True)
        if k == 0:
            top = transforms.blended_transform_factory(a.transData, a.transAxes)
            for m in modes:
                a.text(m['time_s'], 1.02, m['mode'], transform=top, rotation=35,
                       va='bottom', ha='left', fontsize=8, color='C2')
            a.legend(loc='lower right', fontsize=8)
    a.set_xlabel('time (s)')
    return _save(fig, path)


def sweep_grid(table: pd.DataFrame) -> SweepGrid:
    """The grid of a sweep's results table (``approach_speed_mps`` x ``crosswind_mps``).

    Raises:
        ReportError: the table is not a grid sweep's, or has fewer than two values on an
            axis (no contour can be drawn).
    """
    from terminal_sim_ros.study.grid import COLUMNS
    missing_cols = [c for c in COLUMNS if c not in table.columns]
    if missing_cols:
        raise ReportError(f'not a grid sweep results table (no column {missing_cols[0]})')
    speeds = np.array(sorted(set(table['approach_speed_mps'].astype(float))))
    winds = np.array(sorted(set(table['crosswind_mps'].astype(float))))
    if len(speeds) < 2 or len(winds) < 2:
        raise ReportError(f'a contour map needs at least 2 approach speeds and 2 crosswinds, '
                          f'the table has {len(speeds)} and {len(winds)}')
    shape = (len(winds), len(speeds))
    clearance, lateral = np.full(shape, np.nan), np.full(shape, np.nan)
    failed = np.zeros(shape, dtype=bool)
    missing = np.ones(shape, dtype=bool)
    for rec in table.to_dict('records'):
        i = int(np.searchsorted(winds, float(rec['crosswind_mps'])))
        j = int(np.searchsorted(speeds, float(rec['approach_speed_mps'])))
        missing[i, j] = False
        if rec['status'] == 'ok':
            clearance[i, j] = float(rec['min_wingtip_clearance_m'])
            lateral[i, j] = float(rec['max_lateral_gear_load_n'])
        else:
            failed[i, j] = True
    return SweepGrid(speeds, winds, clearance, lateral, failed, missing)


def sweep_worst(table: pd.DataFrame, weight_n: float) -> dict[str, Any] | None:
    """The worst cases of a sweep (None if no ok case has both figures): the smallest wingtip
    clearance, with that case's lateral load, and the largest lateral gear load, against
    23.485."""
    ok = table[table['status'] == 'ok']
    # an ok row whose figure is NaN (a table edited or written by hand) cannot be the worst
    tips = ok[np.isfinite(ok['min_wingtip_clearance_m'].astype(float))]
    lats = ok[np.isfinite(ok['max_lateral_gear_load_n'].astype(float))]
    if not len(tips) or not len(lats):
        return None
    # pandas-stubs type idxmin/idxmax as a Hashable, which .loc's overloads do not take
    tip = tips.loc[tips['min_wingtip_clearance_m'].astype(float).idxmin()]  # type: ignore[call-overload]
    lat = lats.loc[lats['max_lateral_gear_load_n'].astype(float).idxmax()]  # type: ignore[call-overload]
    cond = side_load_condition(weight_n)
    load = float(lat['max_lateral_gear_load_n'])
    return {
        'cases': len(table), 'ok': len(ok), 'failed': int((table['status'] != 'ok').sum()),
        'worst_case': str(tip['case_id']),
        'worst_speed_mps': float(tip['approach_speed_mps']),
        'worst_crosswind_mps': float(tip['crosswind_mps']),
        'worst_clearance_m': float(tip['min_wingtip_clearance_m']),
        'worst_case_lateral_n': float(tip['max_lateral_gear_load_n']),
        'max_lateral_case': str(lat['case_id']),
        'max_lateral_speed_mps': float(lat['approach_speed_mps']),
        'max_lateral_crosswind_mps': float(lat['crosswind_mps']),
        'max_lateral_n': load, 'weight_n': weight_n,
        'max_lateral_over_weight': load / weight_n,
        'max_lateral_over_inboard': load / cond['inboard_n'],
        'max_lateral_over_outboard': load / cond['outboard_n'],
        **{f'far23_485_{k}': v for k, v in cond.items()},
    }


def contour_figure(grid: SweepGrid, quantity: str, path: Path, weight_n: float) -> Path:
    """A filled contour map of ``quantity`` (``clearance`` or ``lateral``) over approach
    speed and crosswind, grid points dotted, failed (x) and missing (o) cases and the worst
    case (star) marked."""
    plt = _pyplot()
    if quantity == 'clearance':
        z, label, fmt = grid.clearance_m, 'minimum wingtip clearance (m)', '%.2f'
        worst_flat = np.nanargmin(z) if np.isfinite(z).any() else None
        title = 'Minimum wingtip clearance'
    else:
        z, label, fmt = grid.lateral_n, 'maximum lateral gear load (N)', '%.0f'
        worst_flat = np.nanargmax(z) if np.isfinite(z).any() else None
        cond = side_load_condition(weight_n)
        title = (f'Maximum lateral gear load (W = {weight_n / 1e3:.2f} kN; 14 CFR 23.485: '
                 f'0.5 W = {cond["inboard_n"] / 1e3:.1f} kN in, 0.33 W = '
                 f'{cond["outboard_n"] / 1e3:.1f} kN out)')
    vx, vy = np.meshgrid(grid.speeds_mps, grid.crosswinds_mps)
    fig, ax = plt.subplots(figsize=(8, 6))
    if np.isfinite(z).sum() >= 3:
        masked = np.ma.masked_invalid(z)
        filled = ax.contourf(vx, vy, masked, levels=12, cmap='viridis')
        lines = ax.contour(vx, vy, masked, levels=filled.levels[::2], colors='k',
                           linewidths=0.6)
        ax.clabel(lines, fmt=fmt, fontsize=7)
        fig.colorbar(filled, ax=ax, label=label)
    ok = np.isfinite(z)
    ax.plot(vx[ok], vy[ok], 'k.', ms=4, label='case', clip_on=False)
    if grid.failed.any():
        ax.plot(vx[grid.failed], vy[grid.failed], 'rx', ms=10, mew=2, label='failed',
                clip_on=False)
    if grid.missing.any():
        ax.plot(vx[grid.missing], vy[grid.missing], 'o', mfc='none', mec='r', ms=9,
                label='not run', clip_on=False)
    if worst_flat is not None:
        i, j = np.unravel_index(int(worst_flat), z.shape)
        ax.plot([vx[i, j]], [vy[i, j]], '*', color='orange', mec='k', ms=16, clip_on=False,
                zorder=5,
                label=f'worst: {fmt % z[i, j]} {label.split("(")[1][:-1]} at '
                      f'{vx[i, j]:g} m/s, {vy[i, j]:g} m/s')
    ax.set_xlabel('approach speed (m/s)')
    ax.set_ylabel('crosswind from the left (m/s)')
    ax.set_title(f'{title}\nwing-low autoland to a stop over approach speed and crosswind',
                 fontsize=9)
    ax.legend(loc='lower left', fontsize=8, framealpha=0.9)
    return _save(fig, path)


# --- numbers ---------------------------------------------------------------------------------
def _landing_numbers(figure: str, result: RunResult) -> list[Number]:
    s = result.summary.to_dict()
    td = _touchdown(result)
    run = result.scenario.name
    legs = result.history.leg_names
    from terminal_sim_ros.core.metrics import main_legs
    mains = main_legs(legs)
    out = [Number(figure, run, 'touchdown_time', td['time_s'], 's'),
           Number(figure, run, 'touchdown_x', td['x_m'], 'm'),
           Number(figure, run, 'touchdown_y', td['y_m'], 'm'),
           Number(figure, run, 'touchdown_order', ' > '.join(td['order']), ''),
           Number(figure, run, 'touchdown_sink_rate', td['sink_rate_mps'], 'm/s'),
           Number(figure, run, 'touchdown_pitch', td['pitch_deg'], 'deg'),
           Number(figure, run, 'touchdown_roll', td['roll_deg'], 'deg'),
           Number(figure, run, 'touchdown_heading', td['heading_deg'], 'deg'),
           Number(figure, run, 'touchdown_flight_path', td['flight_path_deg'], 'deg'),
           Number(figure, run, 'touchdown_alpha',
                  math.degrees(_interp(td['time_s'], result, 'alpha_rad')), 'deg'),
           Number(figure, run, 'touchdown_sideslip',
                  math.degrees(_interp(td['time_s'], result, 'beta_rad')), 'deg'),
           Number(figure, run, 'touchdown_airspeed', td['airspeed_mps'], 'm/s'),
           Number(figure, run, 'max_main_gear_vertical',
                  max(s['gear'][leg]['max_vertical_n'] for leg in mains), 'N'),
           Number(figure, run, 'max_nose_gear_vertical',
                  max([s['gear'][leg]['max_vertical_n'] for leg in legs if leg not in mains],
                      default=0.0), 'N'),
           Number(figure, run, 'max_lateral_gear_load',
                  max(g['max_lateral_n'] for g in s['gear'].values()), 'N'),
           Number(figure, run, 'min_wingtip_clearance',
                  min(s['clearance_min_m'][p] for p in ('left_wingtip', 'right_wingtip')),
                  'm'),
           Number(figure, run, 'min_propeller_clearance', s['clearance_min_m']['propeller'],
                  'm'),
           Number(figure, run, 'strikes', len(s['strikes']), 'count'),
           Number(figure, run, 'bounces', s['bounces'], 'count')]
    if s['stopped']:
        out += [Number(figure, run, 'stop_time', s['stop_time_s'], 's'),
                Number(figure, run, 'rollout_distance', s['rollout_distance_m'], 'm'),
                Number(figure, run, 'max_lateral_deviation', s['max_lateral_deviation_m'],
                       'm')]
    return out


def _sweep_numbers(worst: dict[str, Any] | None, table: pd.DataFrame) -> list[Number]:
    fig = 'sweep'
    n_ok = int((table['status'] == 'ok').sum())
    out = [Number(fig, 'all', 'cases', len(table), 'count'),
           Number(fig, 'all', 'failed', len(table) - n_ok, 'count')]
    if worst is None:
        return out
    w = worst
    out += [Number(fig, w['worst_case'], 'min_wingtip_clearance', w['worst_clearance_m'], 'm'),
            Number(fig, w['worst_case'], 'approach_speed', w['worst_speed_mps'], 'm/s'),
            Number(fig, w['worst_case'], 'crosswind', w['worst_crosswind_mps'], 'm/s'),
            Number(fig, w['worst_case'], 'max_lateral_gear_load', w['worst_case_lateral_n'],
                   'N'),
            Number(fig, w['max_lateral_case'], 'max_lateral_gear_load', w['max_lateral_n'],
                   'N'),
            Number(fig, w['max_lateral_case'], 'approach_speed', w['max_lateral_speed_mps'],
                   'm/s'),
            Number(fig, w['max_lateral_case'], 'crosswind', w['max_lateral_crosswind_mps'],
                   'm/s'),
            Number(fig, 'all', 'weight', w['weight_n'], 'N'),
            Number(fig, 'all', 'max_lateral_over_weight', w['max_lateral_over_weight'], '1'),
            Number(fig, 'all', 'far23_485_inboard_side_load', w['far23_485_inboard_n'], 'N'),
            Number(fig, 'all', 'far23_485_outboard_side_load', w['far23_485_outboard_n'], 'N'),
            Number(fig, 'all', 'far23_485_vertical_per_main', w['far23_485_vertical_per_main_n'],
                   'N'),
            Number(fig, 'all', 'max_lateral_over_inboard_side_load',
                   w['max_lateral_over_inboard'], '1'),
            Number(fig, 'all', 'max_lateral_over_outboard_side_load',
                   w['max_lateral_over_outboard'], '1')]
    return out


def write_numbers(numbers: Sequence[Number], path: Path) -> Path:
    """``numbers.csv``: one row per number (figure, run, quantity, value, unit)."""
    with atomic_open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(NUMBER_COLUMNS)
        for n in numbers:
            value = f'{n.value:.6g}' if isinstance(n.value, float) else str(n.value)
            w.writerow([n.figure, n.run, n.quantity, value, n.unit])
    return path


def read_sweep_results(sweep_dir: str | os.PathLike[str]) -> pd.DataFrame:
    """The results table of a finished grid sweep in ``sweep_dir``.

    Raises:
        ReportError: no such directory, no results table in it, or not a grid table.
    """
    from terminal_sim_ros.study import read_results
    from terminal_sim_ros.study.errors import SweepError
    path = Path(sweep_dir)
    if not path.is_dir():
        raise ReportError(f'{path}: no such sweep results directory')
    try:
        table = read_results(path)
    except SweepError as err:
        raise ReportError(str(err)) from None
    if table is None:
        raise ReportError(f'{path}: no results.parquet (run terminal-sim sweep '
                          f'config/sweeps/{SWEEP_SPEC}.yaml --out {path})')
    return table


def _sweep_weight_n() -> float:
    from terminal_sim_ros.scenario import load_scenario
    from terminal_sim_ros.study import load_sweep
    spec = load_sweep(SWEEP_SPEC)
    return load_scenario(spec.base_scenario).aircraft.mass_kg * G0_MPS2


def write_report(out_dir: str | os.PathLike[str], *,
                 sweep_results: str | os.PathLike[str] | None = None,
                 dt_s: float | None = None, workers: int = 2,
                 progress: bool | IO[str] = True) -> Report:
    """Run the report's cases and write its figures and ``numbers.csv`` into ``out_dir``.

    Args:
        out_dir: output directory (created if needed).
        sweep_results: a finished grid sweep's results directory; None runs the shipped
            ``wingtip_clearance`` sweep into ``out_dir/sweep`` (resumable, as
            ``terminal-sim sweep``).
        dt_s: integration step of the three offline runs (default: each scenario's).
        workers: worker processes for the sweep when it is run here.
        progress: where progress lines go (True: stderr, False: nowhere).

    Raises:
        ReportError: a bad sweep results directory, or a run without a touchdown.
    """
    stream: IO[str] | None = (sys.stderr if progress else None) if isinstance(
        progress, bool) else progress

    def say(text: str) -> None:
        if stream is not None:
            stream.write(f'terminal-sim report: {text}\n')
            stream.flush()

    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ReportError(f'{out}: exists and is not a directory')
    table = read_sweep_results(sweep_results) if sweep_results is not None else None
    if table is not None:
        sweep_grid(table)                       # fail before the runs, not after them
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    numbers: list[Number] = []

    say(f'running {GE_SCENARIOS[0]} and {GE_SCENARIOS[1]}')
    ge, no_ge = (_run(name, dt_s) for name in GE_SCENARIOS)
    files.append(ground_effect_figure(ge, no_ge, out / 'ground_effect.png'))
    numbers += _landing_numbers('ground_effect', ge) + _landing_numbers('ground_effect', no_ge)

    say(f'running {CROSSWIND_SCENARIO}')
    xw = _run(CROSSWIND_SCENARIO, dt_s)
    files.append(crosswind_figure(xw, out / f'{CROSSWIND_SCENARIO}.png'))
    numbers += _landing_numbers('crosswind', xw)

    if sweep_results is None:
        from terminal_sim_ros.study import load_sweep, run_sweep
        sweep_dir = out / 'sweep'
        say(f'running the {SWEEP_SPEC} sweep into {sweep_dir} ({workers} workers)')
        table = run_sweep(load_sweep(SWEEP_SPEC), sweep_dir, workers=workers,
                          progress=stream if stream is not None else False).table
    else:
        sweep_dir = Path(sweep_results)
    assert table is not None
    weight = _sweep_weight_n()
    grid = sweep_grid(table)
    files.append(contour_figure(grid, 'clearance', out / 'sweep_clearance.png', weight))
    files.append(contour_figure(grid, 'lateral', out / 'sweep_lateral_load.png', weight))
    worst = sweep_worst(table, weight)
    numbers += _sweep_numbers(worst, table)
    files.append(write_numbers(numbers, out / NUMBERS_NAME))
    return Report(tuple(files), tuple(numbers), tuple(_summary(ge, no_ge, xw, worst)),
                  sweep_dir)


def _summary(ge: RunResult, no_ge: RunResult, xw: RunResult,
             worst: dict[str, Any] | None) -> list[str]:
    a, b, c = (r.summary.to_dict()['touchdown'] for r in (ge, no_ge, xw))
    tips = min(xw.summary.clearance_min_m[p] for p in ('left_wingtip', 'right_wingtip'))
    lines = [f'ground effect: touchdown {a["time_s"]:.2f} s at x {a["x_m"]:.0f} m with, '
             f'{b["time_s"]:.2f} s at x {b["x_m"]:.0f} m without (pitch {a["pitch_deg"]:.1f} '
             f'/ {b["pitch_deg"]:.1f} deg, sink {a["sink_rate_mps"]:.2f} / '
             f'{b["sink_rate_mps"]:.2f} m/s)',
             f'crosswind 8 m/s: touchdown {c["time_s"]:.2f} s at x {c["x_m"]:.0f} m, '
             f'y {c["y_m"]:.2f} m, order {" > ".join(c["order"])}, roll '
             f'{c["roll_deg"]:.1f} deg; min wingtip clearance {tips:.3f} m']
    if worst is None:
        lines.append('sweep: no ok case with a clearance and a lateral load (none ok, or NaN)')
        return lines
    w = worst
    lines += [f'sweep: {w["cases"]} cases, {w["failed"]} failed; worst case {w["worst_case"]} '
              f'({w["worst_speed_mps"]:g} m/s, {w["worst_crosswind_mps"]:g} m/s crosswind): '
              f'min wingtip clearance {w["worst_clearance_m"]:.3f} m, max lateral gear load '
              f'{w["worst_case_lateral_n"]:.0f} N',
              f'largest lateral gear load {w["max_lateral_n"]:.0f} N ({w["max_lateral_case"]}) '
              f'= {w["max_lateral_over_weight"]:.2f} W (W = {w["weight_n"]:.0f} N): '
              f'{w["max_lateral_over_inboard"]:.2f} of the 14 CFR 23.485 inboard side load '
              f'(0.5 W = {w["far23_485_inboard_n"]:.0f} N), '
              f'{w["max_lateral_over_outboard"]:.2f} of its outboard one (0.33 W = '
              f'{w["far23_485_outboard_n"]:.0f} N)']
    return lines

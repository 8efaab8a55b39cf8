"""Offline runs: a scenario through the compiled closed loop, without ROS.

One compiled loop advances the wind model and the airplane step by step (and the pilot law,
where a scenario flies one), recording a history row per step. The same loop serves
``terminal-sim sim``, the sweeps and the benchmarks; the ROS nodes call the same step
function one step at a time.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from numba import njit

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.aero import AeroArrays
from terminal_sim_ros.core.errors import ConfigError, NumericalError
from terminal_sim_ros.core.integrator import step
from terminal_sim_ros.core.metrics import summarize, summary_outputs
from terminal_sim_ros.core.model import derivatives
from terminal_sim_ros.core.simulation import History, Simulation
from terminal_sim_ros.core.trim import TrimResult
from terminal_sim_ros.pilot.law import MODE_NAMES, pilot_step
from terminal_sim_ros.scenario import Scenario, initial_condition
from terminal_sim_ros.wind.step import OUT_SIZE, init_wind_state, pack_wind, wind_step

Arr = npt.NDArray[np.float64]
IArr = npt.NDArray[np.int64]


@njit(cache=True, error_model='numpy')
def run_loop(x: Arr, act: Arr, cmd: Arr, env: Arr, p: Arr, aero: AeroArrays, t0: float,
             dt: float, n_steps: int, hold_after_stop_s: float, y: Arr, events: Arr,
             n_events: int, peaks: Arr, work: Arr, ywork: Arr, hist: Arr, wparams: Arr,
             wstate: Arr, wout: Arr, pilot_on: bool, pparams: Arr, pstate: Arr,
             mode_events: Arr, substeps: int, yk: Arr, ycols: IArr) -> tuple[int, int, int]:
    """Run up to ``n_steps``; each row of ``hist`` is t, x, act, y, env, cmd at a step's start,
    or, with ``ycols`` not empty, only t, x and the outputs ``y[ycols]`` (a summary-only run:
    a quarter of the row, :func:`terminal_sim_ros.core.metrics.summary_outputs`).

    Every ``substeps`` steps (one control period) the outputs ``yk`` are evaluated at the
    current state in the wind in force, the wind model is evaluated at the airplane (first
    the wind, then ``yk``, at the start of the run) and, with ``pilot_on``, the pilot law
    sets the commands from the state and ``yk``; wind and commands hold over the period
    (the node graph does the same exchange once per period). Each change of the pilot's
    mode is a row (time, mode) of ``mode_events``. Ends ``hold_after_stop_s`` after the
    first stop event (negative: never). Returns the steps taken (-1 - k on a NaN at step
    k), the count of events and the count of mode changes.
    """
    nx = x.shape[0]
    t = t0
    stop_time = -1.0
    taken = n_steps
    mode = -1
    n_modes = 0
    dt_ctrl = dt * substeps
    # flags of type bool, not literals: the compiled model and step the Python callers use
    # serve here too (numba compiles a function again for each literal argument value)
    yes = bool(True)
    no = bool(False)
    for k in range(n_steps):
        if k % substeps == 0:
            # a control period starts: the outputs at this state (in the wind in force) are
            # what the wind model and the pilot read, and what a live graph publishes
            if k == 0:
                wind_step(wparams, wstate, t, x, -x[2], y[L.Y_AIRSPEED_MPS], 0.0, wout)
                for i in range(L.N_ENV):
                    env[i] = wout[i]
                derivatives(x, act, env, p, aero, work[0:nx], yk, yes)
            else:
                derivatives(x, act, env, p, aero, work[0:nx], yk, yes)
                wind_step(wparams, wstate, t, x, -x[2], yk[L.Y_AIRSPEED_MPS], dt_ctrl, wout)
                for i in range(L.N_ENV):
                    env[i] = wout[i]
            if pilot_on:
                new_mode = pilot_step(pparams, pstate, t, dt_ctrl, x, yk, act, cmd)
                if new_mode != mode and n_modes < mode_events.shape[0]:
                    mode_events[n_modes, 0] = t
                    mode_events[n_modes, 1] = new_mode
                    n_modes += 1
                mode = new_mode
        hist[k, 0] = t
        hist[k, 1:1 + nx] = x
        before = n_events
        n_events = step(x, act, cmd, env, p, aero, t, dt, y, events, n_events, peaks, work,
                        ywork, no)
        if n_events < 0:
            return -1 - k, before, n_modes
        _record_outputs(hist, k, nx, act, y, env, cmd, ycols)
        t = t0 + (k + 1) * dt
        for e in range(before, n_events):
            if events[e, 1] == L.EV_STOP and stop_time < 0.0:
                stop_time = events[e, 0]
        if hold_after_stop_s >= 0.0 and stop_time >= 0.0 and t >= stop_time + hold_after_stop_s:
            taken = k + 1
            break
    derivatives(x, act, env, p, aero, work[0:nx], y, yes)
    hist[taken, 0] = t
    hist[taken, 1:1 + nx] = x
    _record_outputs(hist, taken, nx, act, y, env, cmd, ycols)
    return taken, n_events, n_modes


@njit(cache=True, error_model='numpy', inline='always')
def _record_outputs(hist: Arr, k: int, nx: int, act: Arr, y: Arr, env: Arr, cmd: Arr,
                    ycols: IArr) -> None:
    """Row ``k`` of ``hist`` after its time and state: act, y, env and cmd, or, with
    ``ycols`` not empty, the outputs ``y[ycols]`` alone (:func:`run_loop`)."""
    o = 1 + nx
    if ycols.shape[0] > 0:
        for j in range(ycols.shape[0]):
            hist[k, o + j] = y[ycols[j]]
        return
    ny = y.shape[0]
    hist[k, o:o + L.N_ACT] = act
    o += L.N_ACT
    hist[k, o:o + ny] = y
    o += ny
    hist[k, o:o + L.N_ENV] = env
    o += L.N_ENV
    hist[k, o:o + L.N_ACT] = cmd


@dataclass
class RunResult:
    """A finished offline run."""

    scenario: Scenario
    history: History
    summary: dict[str, Any]
    trim: TrimResult | None
    dt_s: float
    substeps: int = 1                  # integration steps per control period

    @property
    def control_period_s(self) -> float:
        """How often wind and pilot were evaluated (and a live graph would publish)."""
        return self.dt_s * self.substeps


def make_simulation(scn: Scenario, dt_s: float | None = None) -> tuple[Simulation,
                                                                      TrimResult | None]:
    """A :class:`Simulation` at the scenario's initial condition."""
    x0, act0, tr = initial_condition(scn)
    sim = Simulation(scn.aircraft, scn.options, dt_s or scn.run.dt_s, x0, act0)
    return sim, tr


_SCRATCH = threading.local()
_LOOP_READY = False


def loop_ready() -> bool:
    """Whether the compiled loop is loaded in this process: a run went through it here, or
    in the process this one was forked from (a forked Dask worker inherits the code)."""
    return _LOOP_READY


def _history_rows(rows: int, cols: int) -> Arr:
    """A ``rows`` x ``cols`` buffer for the compiled loop's history rows, reused from run to
    run in this thread, one per row width (a sweep runs thousands of landings a process: a
    fresh buffer of a 90 s run at 200 Hz is 20 MB of page faults each time). Rows the loop
    has not written hold whatever an earlier run left; callers copy what they keep before
    the next run."""
    bufs = getattr(_SCRATCH, 'hist', None)
    if bufs is None:
        bufs = _SCRATCH.hist = {}
    buf = bufs.get(cols)
    if buf is None or buf.shape[0] < rows:
        buf = bufs[cols] = np.empty((max(rows, buf.shape[0] if buf is not None else 0), cols))
    return buf[:rows]


def run_scenario(scn: Scenario, dt_s: float | None = None,
                 duration_s: float | None = None) -> RunResult:
    """Run a scenario offline and summarize it."""
    return _run(scn, dt_s, duration_s, keep_history=True)


def run_summary(scn: Scenario, dt_s: float | None = None,
                duration_s: float | None = None) -> dict[str, Any]:
    """Run a scenario offline and return only its summary (what a sweep case keeps): the
    same run and summary as :func:`run_scenario`, recording per step only what the summary
    reads (time, state and :func:`~terminal_sim_ros.core.metrics.summary_outputs`: 38 of
    146 columns for the Navion) and copying nothing out (a landing 5 % cheaper)."""
    return _run(scn, dt_s, duration_s, keep_history=False).summary


def _run(scn: Scenario, dt_s: float | None, duration_s: float | None, *,
         keep_history: bool) -> RunResult:
    sim, tr = make_simulation(scn, dt_s)
    dt = sim.dt_s
    try:
        substeps = scn.run.substeps(dt)
    except ValueError as err:
        raise ConfigError(scn.source, 'run.control_period_s', str(err)) from None
    duration = duration_s if duration_s is not None else scn.run.duration_s
    n_steps = int(math.ceil(duration / dt - 1e-9))
    wparams = pack_wind(scn.wind, scn.runway.heading_rad, scn.aircraft.wing_span_m)
    wstate = init_wind_state(scn.wind)
    wout = np.zeros(OUT_SIZE)
    ycols = (np.zeros(0, dtype=np.int64) if keep_history else
             np.array(summary_outputs(sim.n_legs, sim.n_points), dtype=np.int64))
    width = sim.history_width() + L.N_ACT if keep_history else 1 + len(sim.x) + len(ycols)
    hist = _history_rows(n_steps + 1, width)
    pilot_on, pparams, pstate = pilot_arrays(scn, sim, tr)
    mode_events = np.zeros((256, 2))
    _warm_up(sim, hist, wparams, wstate, wout, pilot_on, pparams, pstate, mode_events,
             substeps, ycols)
    global _LOOP_READY
    _LOOP_READY = True
    t0 = time.perf_counter()
    taken, n_ev, n_modes = run_loop(
        sim.x, sim.act, sim.cmd, sim.env, sim.p, sim.aero_arrays, sim.time_s, dt, n_steps,
        scn.run.stop_hold_s, sim.y, sim.events, sim.n_events, sim.peaks, sim.work, sim.ywork,
        hist, wparams, wstate, wout, pilot_on, pparams, pstate, mode_events, substeps,
        np.zeros_like(sim.y), ycols)
    wall = time.perf_counter() - t0
    if taken < 0:
        raise NumericalError(f'{scn.name}: the state became NaN at step {-taken - 1}')
    sim.n_events = n_ev
    sim.time_s += taken * dt
    if keep_history:
        h = sim.history_from(hist[:taken + 1, :-L.N_ACT], 0, wall, taken)
        h.extra['cmd'] = hist[:taken + 1, -L.N_ACT:].copy()
    else:
        h = sim.history_from(hist[:taken + 1], 0, wall, taken,
                             y_columns=tuple(int(c) for c in ycols))
    summary = summarize(h, dt)
    if pilot_on:
        summary['pilot_modes'] = [{'time_s': float(mode_events[i, 0]),
                                   'mode': MODE_NAMES.get(int(mode_events[i, 1]), '?')}
                                  for i in range(n_modes)]
    summary['control_period_s'] = dt * substeps
    return RunResult(scn, h, summary, tr, dt, substeps)


def _warm_up(sim: Simulation, hist: Arr, wparams: Arr, wstate: Arr, wout: Arr,
             pilot_on: bool, pparams: Arr, pstate: Arr, mode_events: Arr,
             substeps: int, ycols: IArr) -> None:
    """Compile (or load from the cache) the loop on copies, so wall times exclude it."""
    c = np.copy
    run_loop(c(sim.x), c(sim.act), c(sim.cmd), c(sim.env), sim.p, sim.aero_arrays,
             sim.time_s, sim.dt_s, 0, -1.0, c(sim.y), c(sim.events), 0, c(sim.peaks),
             c(sim.work), c(sim.ywork), c(hist[:1]), wparams, c(wstate), c(wout), pilot_on,
             pparams, c(pstate), c(mode_events), substeps, c(sim.y), ycols)


def pilot_arrays(scn: Scenario, sim: Simulation, tr: TrimResult | None
                 ) -> tuple[bool, Arr, Arr]:
    """Whether the pilot flies, and its packed parameters and initial state."""
    if scn.pilot is None:
        return False, np.zeros(1), np.zeros(1)
    from terminal_sim_ros.pilot.config import init_pilot_state, pack_pilot
    pparams = pack_pilot(scn.pilot, scn, sim, tr)
    return True, pparams, init_pilot_state(scn.pilot, pparams)

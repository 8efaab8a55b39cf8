"""The public Python API: load a scenario, fly it, sweep it.

    import terminal_sim_ros as ts
    scenario = ts.load_scenario('calm_no_flare')
    run = ts.simulate(scenario)                       # the scenario's own autoland
    run = ts.simulate(scenario, controller=MyController(), duration_s=15.0)
    run.summary.to_dict()                             # terminal-sim sim --json
    run.history.to_pandas()                           # terminal-sim sim --csv

Everything here is ROS-free. ``docs/api.md`` documents each call with examples.
"""

from __future__ import annotations

from pathlib import Path
from typing import IO, Any

from terminal_sim_ros.scenario import Scenario, load_scenario
from terminal_sim_ros.session.controller import Controller
from terminal_sim_ros.session.session import RunResult, Session

__all__ = ['load_scenario', 'run_sweep', 'simulate']


def simulate(scenario: Scenario | str | Path, controller: Controller | None = None, *,
             dt_s: float | None = None, duration_s: float | None = None) -> RunResult:
    """Fly a scenario offline and return its history and summary.

    Args:
        scenario: a loaded scenario, or its name (``config/scenarios``) or YAML file.
        controller: flies the airplane (an object with ``command(obs)``, see
            :class:`~terminal_sim_ros.session.controller.Controller`); ``None``: the
            scenario's own controls (its autoland or take-off pilot, or the held initial
            commands), compiled.
        dt_s: integration step (default: the scenario's ``run.dt_s``).
        duration_s: simulated time (default: the scenario's ``run.duration_s``).

    Raises:
        ConfigError: a bad scenario file or key (one line naming them).
        ControllerError: the controller answered with something that cannot fly.
        NumericalError: the state became NaN.
    """
    scn = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    session = Session(scn, dt_s, duration_s)
    return session.run() if controller is None else session.fly(controller)


def run_sweep(spec: Any, out_dir: str | Path, *, workers: int = 2,
              scheduler: str | None = None, progress: bool | IO[str] = False,
              force: bool = False) -> Any:
    """Run a sweep (grid or Monte Carlo) on Dask and write its table to ``out_dir``.

    Args:
        spec: a loaded spec, or its name (``config/sweeps``) or YAML file.
        out_dir: the results directory (``results.parquet``, ``results.csv``; a Monte
            Carlo's ``summary.json``); cases already done there are reused.
        workers: local worker processes (1: in this process); ignored with ``scheduler``.
        scheduler: the address of a running Dask scheduler.
        progress: where progress goes (True: stderr; False: nowhere; or a stream).
        force: replace the results of another study (a different spec) in ``out_dir``;
            without it such a directory is refused (SweepError).

    Returns:
        :class:`terminal_sim_ros.study.runner.SweepResult` (``.table`` is a DataFrame).
    """
    from terminal_sim_ros.study import load_sweep
    from terminal_sim_ros.study import run_sweep as _run_sweep
    loaded = load_sweep(spec) if isinstance(spec, str | Path) else spec
    return _run_sweep(loaded, out_dir, scheduler=scheduler, workers=workers,
                      progress=progress, force=force)

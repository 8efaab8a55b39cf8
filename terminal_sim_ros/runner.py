"""Offline runs: a scenario to its result through the session's compiled loop, without ROS.

These are the entry points of ``terminal-sim sim``, the sweeps and the benchmarks; all of
them build a :class:`~terminal_sim_ros.session.Session` and run it
(:meth:`~terminal_sim_ros.session.Session.run`, the scenario's own pilot, or
:meth:`~terminal_sim_ros.session.Session.fly`, a Python controller).
"""

from __future__ import annotations

from terminal_sim_ros.scenario import Scenario
from terminal_sim_ros.session.controller import Controller
from terminal_sim_ros.session.session import (
    RunResult,
    Session,
    loop_ready,
    make_simulation,
    pilot_arrays,
)
from terminal_sim_ros.session.summary import RunSummary

__all__ = ['RunResult', 'loop_ready', 'make_simulation', 'pilot_arrays', 'run_scenario',
           'run_summary']


def run_scenario(scn: Scenario, dt_s: float | None = None, duration_s: float | None = None,
                 *, controller: Controller | None = None) -> RunResult:
    """Run a scenario offline: its own pilot (or held commands), or ``controller``."""
    session = Session(scn, dt_s, duration_s)
    if controller is None:
        return session.run()
    return session.fly(controller)


def run_summary(scn: Scenario, dt_s: float | None = None,
                duration_s: float | None = None) -> RunSummary:
    """Run a scenario offline and return only its summary (what a sweep case keeps): the
    same run and summary as :func:`run_scenario`, recording per step only what the summary
    reads (:func:`~terminal_sim_ros.core.metrics.summary_outputs`) into a reused buffer."""
    return Session(scn, dt_s, duration_s, summary_only=True).run().summary

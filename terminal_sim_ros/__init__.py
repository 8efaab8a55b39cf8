"""terminal_sim_ros: nonlinear simulator of aircraft terminal maneuvers with landing gear and
ground effect, offline and as a ROS 2 node graph.

The public Python API (``docs/api.md``)::

    import terminal_sim_ros as ts
    run = ts.simulate(ts.load_scenario('crosswind_8mps'))
    print(run.summary.touchdown.sink_rate_mps)

Names are imported on first use, so that ``import terminal_sim_ros`` (and the command line)
stays quick.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = '0.1.0'

# public name -> module that defines it
_EXPORTS = {
    'load_scenario': 'terminal_sim_ros.scenario',
    'Scenario': 'terminal_sim_ros.scenario',
    'simulate': 'terminal_sim_ros.api',
    'run_sweep': 'terminal_sim_ros.api',
    'load_sweep': 'terminal_sim_ros.study.spec',
    'Session': 'terminal_sim_ros.session.session',
    'RunResult': 'terminal_sim_ros.session.session',
    'ControllerError': 'terminal_sim_ros.session.session',
    'Controller': 'terminal_sim_ros.session.controller',
    'Observation': 'terminal_sim_ros.session.controller',
    'LegObservation': 'terminal_sim_ros.session.controller',
    'COMMAND_NAMES': 'terminal_sim_ros.session.controller',
    'Autoland': 'terminal_sim_ros.session.autoland',
    'RunSummary': 'terminal_sim_ros.session.summary',
    'Touchdown': 'terminal_sim_ros.session.summary',
    'GearPeaks': 'terminal_sim_ros.session.summary',
    'History': 'terminal_sim_ros.core.simulation',
    'TerminalSimError': 'terminal_sim_ros.core.errors',
    'ConfigError': 'terminal_sim_ros.core.errors',
    'NumericalError': 'terminal_sim_ros.core.errors',
}

__all__ = ['COMMAND_NAMES', 'Autoland', 'ConfigError', 'Controller', 'ControllerError',
           'GearPeaks', 'History', 'LegObservation', 'NumericalError', 'Observation',
           'RunResult', 'RunSummary', 'Scenario', 'Session', 'TerminalSimError', 'Touchdown',
           '__version__', 'load_scenario', 'load_sweep', 'run_sweep', 'simulate']

if TYPE_CHECKING:
    from terminal_sim_ros.api import run_sweep, simulate
    from terminal_sim_ros.core.errors import ConfigError, NumericalError, TerminalSimError
    from terminal_sim_ros.core.simulation import History
    from terminal_sim_ros.scenario import Scenario, load_scenario
    from terminal_sim_ros.session.autoland import Autoland
    from terminal_sim_ros.session.controller import (
        COMMAND_NAMES,
        Controller,
        LegObservation,
        Observation,
    )
    from terminal_sim_ros.session.session import ControllerError, RunResult, Session
    from terminal_sim_ros.session.summary import GearPeaks, RunSummary, Touchdown
    from terminal_sim_ros.study.spec import load_sweep


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)

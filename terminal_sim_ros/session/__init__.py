"""The simulation session: one closed loop for offline runs, studies and the node graph.

- :mod:`.loop`: the compiled control period (wind, controller, steps, stop rule);
- :mod:`.session`: :class:`Session`, a scenario from its initial state to its result;
- :mod:`.controller`: the controller protocol and the observation it reads;
- :mod:`.summary`: the typed run summary.
"""

from terminal_sim_ros.session.controller import (
    COMMAND_NAMES,
    Controller,
    LegObservation,
    Observation,
)
from terminal_sim_ros.session.session import ControllerError, RunResult, Session
from terminal_sim_ros.session.summary import (
    GearPeaks,
    ModeChange,
    RunSummary,
    Strike,
    Touchdown,
    Where,
)

__all__ = ['COMMAND_NAMES', 'Controller', 'ControllerError', 'GearPeaks', 'LegObservation',
           'ModeChange', 'Observation', 'RunResult', 'RunSummary', 'Session', 'Strike',
           'Touchdown', 'Where']

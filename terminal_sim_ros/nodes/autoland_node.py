"""The autoland node: the scenario's pilot law answering every state the dynamics node publishes.

A :class:`~terminal_sim_ros.nodes.controller_node.ControllerNode` flying
:class:`terminal_sim_ros.session.Autoland`, the compiled law the offline loop runs once per
control period (its parameters from the same scenario, airplane and trim as the offline run;
the held commands start at the trimmed actuator positions); it publishes
``/controls/command`` stamped with the state it answers and, on every change, the law's
mode on ``/autoland/mode``. Parameters: those of the controller node without
``controller`` (``config/ros/autoland.yaml``).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

from terminal_sim_ros.nodes import controller_node
from terminal_sim_ros.nodes.common import ParamSpec, run_node
from terminal_sim_ros.nodes.controller_node import ControllerNode

PARAMS: tuple[ParamSpec, ...] = tuple(p for p in controller_node.PARAMS
                                      if p.name != 'controller')


class AutolandNode(ControllerNode):
    """The controller node with the scenario's autoland."""

    PARAMS = PARAMS

    def __init__(self) -> None:
        super().__init__('autoland_node')


def main(args: Sequence[str] | None = None) -> int:
    """Console script ``autoland_node``."""
    return run_node(AutolandNode, args)


if __name__ == '__main__':
    sys.exit(main())

"""The exceptions of the interface package."""

from __future__ import annotations

from terminal_sim_ros.core.errors import TerminalSimError


class InterfaceError(TerminalSimError, ValueError):
    """Values that do not fit the interface (rows of different lengths, a wrong width)."""


class DecodeError(InterfaceError):
    """A message cannot be used: a non-finite number, a wrong frame, a missing name."""

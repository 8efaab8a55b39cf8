"""Validation of the commands on ``/controls/command`` before they reach the physics.

Pure Python (no ROS import), so the rules are unit-tested without DDS; the dynamics node
feeds it the fields of each sensor_msgs/JointState it receives. It implements the command
rules of the graph's contract (bad commands, NaN, unknown names, out of range or stale,
never reach the physics: they are rejected or clipped, counted and reported):

- ``len(names) != len(positions)``: the whole message is rejected (``length_mismatch``);
- header stamp zero (unset; a default-constructed header) once simulation time is past
  zero: rejected (``unstamped``);
- header stamp older than ``now - stale_s``: rejected (``stale``);
- header stamp later than ``now`` + 1 ns (it answers a state not yet published):
  rejected (``future``);
- ``exact`` (lockstep): a stamp other than ``now``, the current period's, is rejected
  (``wrong_stamp``): it answers another state, so it neither completes the exchange nor
  changes the held command;
- an unknown name: that entry is rejected (``unknown_name``), the others are used;
- a name given more than once: every entry of that name is rejected (``duplicate_name``);
- NaN or infinity: that entry is rejected (``non_finite``);
- a value outside the airplane's limits: clipped to the limit and counted (``clipped``).

A message may carry any subset of the command names
(:data:`terminal_sim_ros.core.layout.ACTUATOR_NAMES`: elevator, aileron, rudder, flap and
nose_wheel_steering in rad, throttle, brake_left and brake_right 0..1, signs as
:class:`terminal_sim_ros.core.simulation.Commands`); commands it does not name keep their
held value. A message is *valid* when it is not rejected as a whole and at least one entry
was used; only a valid message can complete a lockstep exchange.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core import layout as L

Arr = npt.NDArray[np.float64]

# the counted reasons, in the order diagnostics show them
MESSAGE_REASONS = ('length_mismatch', 'unstamped', 'stale', 'future', 'wrong_stamp')
ENTRY_REASONS = ('unknown_name', 'duplicate_name', 'non_finite')
REASONS = MESSAGE_REASONS + ENTRY_REASONS + ('clipped',)

_INDEX = {name: k for k, name in enumerate(L.ACTUATOR_NAMES)}
_UNIT_RANGE = (L.A_THROTTLE, L.A_BRAKE_LEFT, L.A_BRAKE_RIGHT)   # 0..1 whatever the data say


@dataclass(frozen=True, slots=True)
class CommandLimits:
    """Lowest and highest accepted value of each command, in ``ACTUATOR_NAMES`` order (SI)."""

    min_value: tuple[float, ...]
    max_value: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.min_value) != L.N_ACT or len(self.max_value) != L.N_ACT:
            raise ValueError(f'command limits need {L.N_ACT} entries each')
        for k, (lo, hi) in enumerate(zip(self.min_value, self.max_value, strict=True)):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise ValueError(f'command limits of {L.ACTUATOR_NAMES[k]}: [{lo}, {hi}]')

    @staticmethod
    def from_params(params: npt.ArrayLike) -> CommandLimits:
        """The actuator position limits of the packed model parameters (``Simulation.p``).

        These are the aircraft data's surface and throttle limits
        (:func:`terminal_sim_ros.core.aircraft.pack_params`, ``P_ACT0 + NP_ACT k``: min,
        max); throttle and brakes are further held to 0..1.
        """
        p = np.asarray(params, dtype=np.float64)
        lo = [float(p[L.P_ACT0 + L.NP_ACT * k + L.AP_MIN]) for k in range(L.N_ACT)]
        hi = [float(p[L.P_ACT0 + L.NP_ACT * k + L.AP_MAX]) for k in range(L.N_ACT)]
        for k in _UNIT_RANGE:
            lo[k] = max(lo[k], 0.0)
            hi[k] = min(hi[k], 1.0)
        return CommandLimits(tuple(lo), tuple(hi))


@dataclass(frozen=True, slots=True)
class FilterResult:
    """What one command message does to the held commands.

    Attributes:
        command: the new held commands (a read-only copy; ``ACTUATOR_NAMES`` order).
        valid: the message was not rejected and at least one entry was used.
        used: the names whose value was taken (clipped ones included), in message order.
        counts: per reason of :data:`REASONS`, how many times it applied (zeros omitted).
    """

    command: Arr
    valid: bool
    used: tuple[str, ...]
    counts: Mapping[str, int]

    @property
    def rejected(self) -> bool:
        """The message as a whole was rejected, or none of its entries could be used."""
        return not self.valid


def filter_command(names: Sequence[str], positions: Sequence[float], *, stamp_ns: int,
                   now_ns: int, held: npt.ArrayLike, limits: CommandLimits,
                   stale_s: float, exact: bool = False) -> FilterResult:
    """Apply one command message to the held commands (the rules of the module docstring).

    Args:
        names: the JointState ``name`` entries.
        positions: the JointState ``position`` entries (SI).
        stamp_ns: the message's header stamp (ns of simulation time).
        now_ns: the current simulation time (ns): the stamp of the latest published state.
        held: the commands in force (``ACTUATOR_NAMES`` order); never modified.
        limits: the accepted range of each command.
        stale_s: a stamp older than ``now - stale_s`` is stale (s of simulation time).
        exact: only a stamp equal to ``now_ns`` is accepted (lockstep).

    Returns:
        The new commands (a copy of ``held`` with the used entries replaced) and counts.
    """
    cmd = np.array(held, dtype=np.float64, copy=True)
    if cmd.shape != (L.N_ACT,):
        raise ValueError(f'held commands need shape ({L.N_ACT},), got {cmd.shape}')
    counts: dict[str, int] = {}
    reason = None
    if len(names) != len(positions):
        reason = 'length_mismatch'
    elif stamp_ns == 0 and now_ns > 0:
        reason = 'unstamped'
    elif stamp_ns < now_ns - int(round(stale_s * 1e9)):
        reason = 'stale'
    elif stamp_ns > now_ns + 1:
        reason = 'future'
    elif exact and stamp_ns != now_ns:
        reason = 'wrong_stamp'
    if reason is not None:
        return _result(cmd, False, (), {reason: 1})
    seen: dict[str, int] = {}
    for name in names:
        seen[name] = seen.get(name, 0) + 1
    used: list[str] = []
    for name, raw in zip(names, positions, strict=True):
        k = _INDEX.get(name)
        if k is None:
            _add(counts, 'unknown_name')
            continue
        if seen[name] > 1:
            _add(counts, 'duplicate_name')
            continue
        try:
            value = float(raw)
        except (TypeError, ValueError):
            value = math.nan
        if not math.isfinite(value):
            _add(counts, 'non_finite')
            continue
        lo, hi = limits.min_value[k], limits.max_value[k]
        if value < lo or value > hi:
            value = min(max(value, lo), hi)
            _add(counts, 'clipped')
        cmd[k] = value
        used.append(name)
    return _result(cmd, bool(used), tuple(used), counts)


def _add(counts: dict[str, int], key: str) -> None:
    counts[key] = counts.get(key, 0) + 1


def _result(cmd: Arr, valid: bool, used: tuple[str, ...], counts: dict[str, int]
            ) -> FilterResult:
    cmd.flags.writeable = False
    return FilterResult(cmd, valid, used, MappingProxyType(counts))

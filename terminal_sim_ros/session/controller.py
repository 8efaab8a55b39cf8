"""What a controller sees and how it answers: the observation and the controller protocol.

A controller is any object with a method ``command(obs) -> Mapping[str, float]``, called
once per control period with an :class:`Observation` of the state at the period's start;
it returns commands by name (the names and signs of the ROS command topic
``/controls/command``, :data:`COMMAND_NAMES`); names it leaves out keep their held value.
The same object flies a scenario offline (:func:`terminal_sim_ros.simulate`) and in the
node graph (``controller_node``), where the observation is rebuilt from the state
messages, so the two give the same run.

An :class:`Observation` carries exactly what the state topics carry (odometry, air
velocity, specific force and angular acceleration, actuator positions, struts and tire
forces): the rigid-body state, air data, load factors, CG height, actuator positions and
per leg stroke, stroke rate, strut force, contact and tire force. Its names are the
history's column names (``x_rwy_m``, ``theta_rad``, ``airspeed_mps``, ``<leg>_stroke_m``,
...), with frame and unit: ``rwy`` is the runway frame (x along the landing direction, y
right, z down), ``body`` is forward-right-down at the CG.

Optionally a controller has an attribute ``mode`` (a string): read after each command and
recorded, on every change, in the summary's ``pilot_modes``, as the autoland's modes are.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.errors import TerminalSimError

Arr = npt.NDArray[np.float64]

COMMAND_NAMES: tuple[str, ...] = L.ACTUATOR_NAMES
"""Command names with their units and signs: ``elevator`` (rad, trailing edge down
positive), ``aileron`` (rad, right aileron trailing edge down positive: rolls left),
``rudder`` (rad, trailing edge left positive: yaws left), ``flap`` (rad, down positive),
``throttle`` (0..1), ``nose_wheel_steering`` (rad, nose wheel right positive),
``brake_left`` and ``brake_right`` (0..1)."""


@runtime_checkable
class Controller(Protocol):
    """Flies the airplane: commands by name from an observation, once per control period."""

    def command(self, obs: Observation) -> Mapping[str, float]:
        """The commands for the period starting at ``obs.time_s``."""
        ...


@dataclass(frozen=True, slots=True)
class LegObservation:
    """One gear leg as its messages carry it."""

    stroke_m: float
    stroke_rate_mps: float
    strut_force_n: float
    contact: bool
    force_body_n: tuple[float, float, float]    # ground force on the tire, body axes


_STATE = (('x_rwy_m', L.X_P_RWY_M), ('y_rwy_m', L.X_P_RWY_M + 1),
          ('z_rwy_m', L.X_P_RWY_M + 2), ('u_body_mps', L.X_V_BODY_MPS),
          ('v_body_mps', L.X_V_BODY_MPS + 1), ('w_body_mps', L.X_V_BODY_MPS + 2),
          ('phi_rad', L.X_EULER_RAD), ('theta_rad', L.X_EULER_RAD + 1),
          ('psi_rad', L.X_EULER_RAD + 2), ('p_body_radps', L.X_OMEGA_BODY_RADPS),
          ('q_body_radps', L.X_OMEGA_BODY_RADPS + 1),
          ('r_body_radps', L.X_OMEGA_BODY_RADPS + 2))
_OUTPUTS = (('alpha_rad', L.Y_ALPHA_RAD), ('beta_rad', L.Y_BETA_RAD),
            ('airspeed_mps', L.Y_AIRSPEED_MPS), ('qbar_pa', L.Y_QBAR_PA), ('mach', L.Y_MACH),
            ('height_cg_m', L.Y_HEIGHT_CG_M), ('nx_body', L.Y_LOAD_FACTOR),
            ('ny_body', L.Y_LOAD_FACTOR + 1), ('nz_body', L.Y_LOAD_FACTOR + 2),
            ('pdot_body_radps2', L.Y_OMEGA_DOT), ('qdot_body_radps2', L.Y_OMEGA_DOT + 1),
            ('rdot_body_radps2', L.Y_OMEGA_DOT + 2),
            ('u_air_body_mps', L.Y_V_AIR_BODY_MPS), ('v_air_body_mps', L.Y_V_AIR_BODY_MPS + 1),
            ('w_air_body_mps', L.Y_V_AIR_BODY_MPS + 2))
OBSERVATION_NAMES: tuple[str, ...] = tuple(n for n, _ in _STATE + _OUTPUTS)
"""The scalar names of an observation (besides ``time_s``, the surfaces and the legs)."""


class Observation:
    """The state at the start of a control period, by name (see the module docstring).

    Scalars are attributes (``obs.airspeed_mps``) and items (``obs['airspeed_mps']``);
    ``obs.surfaces`` maps command names to actuator positions, ``obs.legs`` leg names to
    :class:`LegObservation`. ``obs.x``, ``obs.y`` and ``obs.act`` are the model's layout
    arrays (:mod:`terminal_sim_ros.core.layout`; outputs the messages do not carry are NaN
    in the graph) for controllers written against the compiled layout, as the built-in
    autoland is.
    """

    __slots__ = ('time_s', 'period_s', 'x', 'y', 'act', 'leg_names')

    def __init__(self, time_s: float, period_s: float, x: Arr, y: Arr, act: Arr,
                 leg_names: tuple[str, ...]) -> None:
        self.time_s = float(time_s)
        self.period_s = float(period_s)
        self.x = _frozen(x)
        self.y = _frozen(y)
        self.act = _frozen(act)
        self.leg_names = leg_names

    def __getitem__(self, name: str) -> float:
        for n, k in _STATE:
            if n == name:
                return float(self.x[k])
        for n, k in _OUTPUTS:
            if n == name:
                return float(self.y[k])
        raise KeyError(f'no observation named {name!r}; names: time_s, '
                       f'{", ".join(OBSERVATION_NAMES)}')

    def __getattr__(self, name: str) -> float:
        if name.startswith('_'):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError as err:
            raise AttributeError(str(err)) from None

    @property
    def surfaces(self) -> dict[str, float]:
        """Actuator positions by command name (rad; throttle and brakes 0..1)."""
        return {n: float(self.act[k]) for k, n in enumerate(COMMAND_NAMES)}

    @property
    def legs(self) -> dict[str, LegObservation]:
        """Each gear leg by name."""
        out = {}
        for i, name in enumerate(self.leg_names):
            o = L.Y_LEG0 + L.NY_LEG * i
            f = o + L.YL_FORCE_BODY_N
            out[name] = LegObservation(
                float(self.y[o + L.YL_STROKE_M]), float(self.y[o + L.YL_STROKE_RATE_MPS]),
                float(self.y[o + L.YL_STRUT_FORCE_N]), bool(self.y[o + L.YL_CONTACT] > 0.5),
                (float(self.y[f]), float(self.y[f + 1]), float(self.y[f + 2])))
        return out

    @property
    def on_ground(self) -> bool:
        """Whether any wheel touches the runway."""
        return any(leg.contact for leg in self.legs.values())

    def to_dict(self) -> dict[str, float]:
        """Every scalar by name, ``time_s`` first."""
        out = {'time_s': self.time_s}
        out.update({n: self[n] for n in OBSERVATION_NAMES})
        return out


def _frozen(a: Arr) -> Arr:
    v = np.array(a, dtype=np.float64)
    v.flags.writeable = False
    return v


class ControllerSpecError(TerminalSimError, ValueError):
    """A controller named on the command line or as a node parameter that cannot be made."""


def load_controller(spec: str) -> Controller:
    """The controller named by ``spec``: ``package.module:Class`` or ``path/file.py:Class``,
    made with no arguments.

    Raises:
        ControllerSpecError: the module, file or class is missing, it cannot be made without
            arguments, or it has no ``command`` method (one line naming which).
    """
    import importlib
    import importlib.util
    import sys
    from pathlib import Path
    where, sep, name = spec.rpartition(':')
    if not sep or not where or not name.isidentifier():
        raise ControllerSpecError(f'controller {spec!r}: expected MODULE:CLASS or '
                                  f'FILE.py:CLASS')
    try:
        if where.endswith('.py'):
            path = Path(where)
            if not path.is_file():
                raise ControllerSpecError(f'controller {spec!r}: no file {where}')
            mod_name = f'_terminal_sim_controller_{path.stem}'
            loader_spec = importlib.util.spec_from_file_location(mod_name, path)
            if loader_spec is None or loader_spec.loader is None:
                raise ControllerSpecError(f'controller {spec!r}: {where} is not a module')
            module = importlib.util.module_from_spec(loader_spec)
            sys.modules[mod_name] = module
            loader_spec.loader.exec_module(module)
        else:
            module = importlib.import_module(where)
    except ControllerSpecError:
        raise
    except Exception as err:  # noqa: BLE001 - any import failure is one line, not a traceback
        raise ControllerSpecError(f'controller {spec!r}: cannot import {where}: '
                                  f'{type(err).__name__}: {err}') from None
    cls = getattr(module, name, None)
    if cls is None:
        raise ControllerSpecError(f'controller {spec!r}: {where} has no {name}')
    try:
        obj = cls()
    except Exception as err:  # noqa: BLE001 - as above
        raise ControllerSpecError(f'controller {spec!r}: {name}() failed: '
                                  f'{type(err).__name__}: {err}') from None
    if not callable(getattr(obj, 'command', None)):
        raise ControllerSpecError(f'controller {spec!r}: {name} has no command(obs) method')
    return obj

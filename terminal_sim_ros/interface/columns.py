"""Named columns of a run: the one table of names, units and where each value lives.

The columns of ``terminal-sim sim --csv`` are ``History.columns()``
(:class:`terminal_sim_ros.core.simulation.History`), built here by :func:`history_columns`
from :func:`history_column_specs`. A bag of the run
read back (:func:`terminal_sim_ros.bag.reader.history_columns`) gives the columns of
:func:`bag_column_specs`: the history columns its topics carry, under the same names and
in the same units, plus a few the history does not hold (the ROS quaternion, the specific
force, the tire force and moment in body axes, the loaded flag).

Names carry frame and unit (``vx_rwy_mps``); ``unit`` spells the unit out (``m/s``, ``1``
for a number without dimension). Every column is SI.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core import layout as L

Arr = npt.NDArray[np.float64]
Block = Literal['time', 'x', 'act', 'y', 'env', 'bag']


@dataclass(frozen=True, slots=True)
class Column:
    """One named column.

    Attributes:
        name: the column name (frame and unit in it).
        unit: the SI unit, ``'1'`` for none.
        block: where a history holds it: ``time``, the state ``x``, the actuators ``act``,
            the outputs ``y``, the environment ``env``; ``bag``: only a bag gives it.
        index: the index in that block (a ``layout`` constant; -1 for ``time`` and ``bag``).
    """

    name: str
    unit: str
    block: Block
    index: int = -1


ACTUATOR_UNITS: Mapping[str, str] = {
    'elevator': 'rad', 'aileron': 'rad', 'rudder': 'rad', 'flap': 'rad', 'throttle': '1',
    'nose_wheel_steering': 'rad', 'brake_left': '1', 'brake_right': '1'}
"""Actuator positions (and commands): surfaces and steering in rad, throttle and brakes
0..1 (core.simulation.Commands)."""


def actuator_column(name: str) -> str:
    """The column of an actuator: its name, with ``_rad`` for an angle."""
    return f'{name}_rad' if ACTUATOR_UNITS[name] == 'rad' else name


_STATE = (('x_rwy_m', 'm'), ('y_rwy_m', 'm'), ('z_rwy_m', 'm'), ('u_body_mps', 'm/s'),
          ('v_body_mps', 'm/s'), ('w_body_mps', 'm/s'), ('phi_rad', 'rad'),
          ('theta_rad', 'rad'), ('psi_rad', 'rad'), ('p_body_radps', 'rad/s'),
          ('q_body_radps', 'rad/s'), ('r_body_radps', 'rad/s'))

STATE_COLUMNS = tuple(n for n, _ in _STATE)
"""The columns of the rigid state ``x[0:12]``, in the state's order."""

_SCALAR_OUTPUTS = (
    ('alpha_rad', 'rad', L.Y_ALPHA_RAD), ('beta_rad', 'rad', L.Y_BETA_RAD),
    ('airspeed_mps', 'm/s', L.Y_AIRSPEED_MPS), ('qbar_pa', 'Pa', L.Y_QBAR_PA),
    ('mach', '1', L.Y_MACH), ('hb', '1', L.Y_HB), ('height_cg_m', 'm', L.Y_HEIGHT_CG_M),
    ('nx_body', '1', L.Y_LOAD_FACTOR), ('ny_body', '1', L.Y_LOAD_FACTOR + 1),
    ('nz_body', '1', L.Y_LOAD_FACTOR + 2), ('vx_rwy_mps', 'm/s', L.Y_V_RWY_MPS),
    ('vy_rwy_mps', 'm/s', L.Y_V_RWY_MPS + 1), ('vz_rwy_mps', 'm/s', L.Y_V_RWY_MPS + 2),
    ('ground_speed_mps', 'm/s', L.Y_GROUND_SPEED_MPS), ('thrust_n', 'N', L.Y_THRUST_N),
    ('alphadot_radps', 'rad/s', L.Y_ALPHADOT_RADPS))

_LEG_OUTPUTS = (('stroke_m', 'm', L.YL_STROKE_M),
                ('stroke_rate_mps', 'm/s', L.YL_STROKE_RATE_MPS),
                ('strut_force_n', 'N', L.YL_STRUT_FORCE_N),
                ('tire_deflection_m', 'm', L.YL_TIRE_DEFLECTION_M),
                ('force_vertical_n', 'N', L.YL_FORCE_VERTICAL_N),
                ('force_longitudinal_n', 'N', L.YL_FORCE_LONG_N),
                ('force_lateral_n', 'N', L.YL_FORCE_LAT_N), ('contact', '1', L.YL_CONTACT))

AXES = 'xyz'


def leg_output_index(n_legs: int, leg: int, field: int) -> int:
    """The ``y`` index of output ``field`` (a ``YL_*`` constant) of leg number ``leg``."""
    if not 0 <= leg < n_legs:
        raise IndexError(f'leg {leg} of {n_legs}')
    return L.Y_LEG0 + L.NY_LEG * leg + field


def point_output_index(n_legs: int, n_points: int, point: int, field: int) -> int:
    """The ``y`` index of output ``field`` (a ``YP_*`` constant) of structure point
    number ``point``."""
    if not 0 <= point < n_points:
        raise IndexError(f'point {point} of {n_points}')
    return L.Y_LEG0 + L.NY_LEG * n_legs + L.NY_POINT * point + field


def tire_force_column(leg: str, axis: str) -> str:
    """The ground force on a tire along body axis ``axis`` (FRD, N)."""
    return f'{leg}_force_{axis}_body_n'


def tire_force_specs(leg_names: Sequence[str]) -> tuple[Column, ...]:
    """The body-axis tire forces of every leg (``y`` outputs a history holds but does not
    list in its columns; ``/gear/<leg>/wrench`` carries them)."""
    n = len(leg_names)
    return tuple(Column(tire_force_column(leg, a), 'N', 'y',
                        leg_output_index(n, i, L.YL_FORCE_BODY_N + k))
                 for i, leg in enumerate(leg_names) for k, a in enumerate(AXES))


def air_velocity_specs() -> tuple[Column, ...]:
    """The velocity w.r.t. the air mass, body FRD axes (``y`` outputs a history holds but
    does not list in its columns; ``/aircraft/airspeed`` carries them)."""
    return tuple(Column(f'{a}_air_body_mps', 'm/s', 'y', L.Y_V_AIR_BODY_MPS + k)
                 for k, a in enumerate('uvw'))


def history_column_specs(leg_names: Sequence[str], point_names: Sequence[str]
                         ) -> tuple[Column, ...]:
    """The columns of ``History.columns()`` (and of ``terminal-sim sim --csv``), in order."""
    n_legs, n_points = len(leg_names), len(point_names)
    cols = [Column('time_s', 's', 'time')]
    cols += [Column(n, u, 'x', k) for k, (n, u) in enumerate(_STATE)]
    cols += [Column(actuator_column(n), ACTUATOR_UNITS[n], 'act', k)
             for k, n in enumerate(L.ACTUATOR_NAMES)]
    cols += [Column(n, u, 'y', k) for n, u, k in _SCALAR_OUTPUTS]
    for k, ax in enumerate(AXES):
        cols.append(Column(f'force_aero_{ax}_body_n', 'N', 'y', L.Y_FORCE_AERO_BODY_N + k))
        cols.append(Column(f'force_gear_{ax}_body_n', 'N', 'y', L.Y_FORCE_GEAR_BODY_N + k))
    cols += [Column(f'moment_aero_{ax}_body_nm', 'N m', 'y', L.Y_MOMENT_AERO_BODY_NM + k)
             for k, ax in enumerate('lmn')]
    cols += [Column(f'{leg}_{f}', u, 'y', leg_output_index(n_legs, i, k))
             for i, leg in enumerate(leg_names) for f, u, k in _LEG_OUTPUTS]
    cols += [Column(f'{pt}_clearance_m', 'm', 'y',
                    point_output_index(n_legs, n_points, j, L.YP_CLEARANCE_M))
             for j, pt in enumerate(point_names)]
    cols += [Column(f'wind_{ax}_rwy_mps', 'm/s', 'env', L.E_WIND_RWY_MPS + k)
             for k, ax in enumerate(AXES)]
    return tuple(cols)


class HistoryRows(Protocol):
    """What :func:`history_columns` reads (core.simulation.History has it)."""

    @property
    def time_s(self) -> Arr: ...

    @property
    def x(self) -> Arr: ...

    @property
    def act(self) -> Arr: ...

    @property
    def env(self) -> Arr: ...

    @property
    def leg_names(self) -> tuple[str, ...]: ...

    @property
    def point_names(self) -> tuple[str, ...]: ...

    def output(self, index: int) -> Arr: ...


def column_values(h: HistoryRows, spec: Column) -> Arr:
    """The values of one history column over the run (a view, not a copy)."""
    if spec.block == 'time':
        return h.time_s
    if spec.block == 'x':
        return h.x[:, spec.index]
    if spec.block == 'act':
        return h.act[:, spec.index]
    if spec.block == 'y':
        return h.output(spec.index)
    if spec.block == 'env':
        return h.env[:, spec.index]
    raise KeyError(f'{spec.name}: only a bag holds it')


def history_columns(h: HistoryRows, specs: Sequence[Column] | None = None) -> dict[str, Arr]:
    """Every column of ``specs`` (default :func:`history_column_specs`) by name."""
    if specs is None:
        specs = history_column_specs(h.leg_names, h.point_names)
    return {c.name: column_values(h, c) for c in specs}


# --- what a bag of the run gives back ------------------------------------------------------
_BAG_HISTORY = frozenset(
    ['time_s'] + [n for n, _ in _STATE] + [actuator_column(n) for n in L.ACTUATOR_NAMES]
    + ['alpha_rad', 'beta_rad', 'airspeed_mps', 'height_cg_m', 'nx_body', 'ny_body',
       'nz_body', 'vx_rwy_mps', 'vy_rwy_mps', 'vz_rwy_mps', 'ground_speed_mps']
    + ['wind_x_rwy_mps', 'wind_y_rwy_mps', 'wind_z_rwy_mps'])
_BAG_LEG = frozenset(['stroke_m', 'stroke_rate_mps', 'strut_force_n', 'force_vertical_n',
                      'contact'])


def bag_column_specs(leg_names: Sequence[str], point_names: Sequence[str]
                     ) -> tuple[Column, ...]:
    """The columns a complete bag of the run gives: the history columns its topics carry
    (same names, units and order), then the bag's own.

    The bag's own: ``q{x,y,z,w}_runway`` (the odometry's orientation), ``{u,v,w}_air_body_mps``
    (air-relative velocity, FRD), ``f{x,y,z}_flu_mps2`` (specific force in ``base_link``),
    per leg the tire force and its moment about the CG in body FRD axes and ``<leg>_loaded``
    (1 while the ground's normal force is positive; the history's ``contact``, a positive
    tire deflection, can hold briefly without load).
    """
    carried = _BAG_HISTORY | {f'{leg}_{f}' for leg in leg_names for f in _BAG_LEG} | {
        f'{pt}_clearance_m' for pt in point_names}
    own = [c for c in history_column_specs(leg_names, point_names) if c.name in carried]
    own += [Column(f'q{a}_runway', '1', 'bag') for a in 'xyzw']
    own += air_velocity_specs()
    own += [Column(f'f{a}_flu_mps2', 'm/s^2', 'bag') for a in AXES]
    own += tire_force_specs(leg_names)
    own += [Column(f'{leg}_moment_{a}_body_nm', 'N m', 'bag') for leg in leg_names for a in AXES]
    own += [Column(f'{leg}_loaded', '1', 'bag') for leg in leg_names]
    return tuple(own)


def unit_of(name: str, leg_names: Sequence[str] = (), point_names: Sequence[str] = ()
            ) -> str:
    """The unit of a history or bag column (``KeyError`` for an unknown name)."""
    for c in bag_column_specs(leg_names, point_names) + history_column_specs(
            leg_names, point_names):
        if c.name == name:
            return c.unit
    raise KeyError(f'no column {name!r} for legs {tuple(leg_names)} and points '
                   f'{tuple(point_names)}')

"""Sweep specifications: a validated grid of landings around a base scenario.

A sweep file (``config/sweeps/<name>.yaml``)::

    schema_version: 1
    name: wingtip_clearance
    description: ...                      # optional
    base_scenario: crosswind_8mps         # scenario name or file (relative to the sweep file)
    start_technique: crab                 # optional, crab (default) or wing_low: how the
                                          # start is trimmed; the pilot keeps its own technique
    wind: {from_relative_deg: -90.0}      # optional: direction of the steady crosswind
    grid:                                 # the cases are the cross product, speeds outermost
      approach_speed_mps: [30.0, 33.0]    # start airspeed (and the pilot's, where set), m/s
      crosswind_mps: [0.0, 8.0]           # steady wind speed, no shear, no turbulence, m/s

``design: monte_carlo`` (default ``grid``) samples the cases instead: see
:mod:`terminal_sim_ros.study.monte_carlo`.

Errors name the file and the key (:class:`~terminal_sim_ros.core.errors.ConfigError`).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from terminal_sim_ros.core.aircraft import resolve_data_file
from terminal_sim_ros.core.config import Section, load_versioned
from terminal_sim_ros.core.errors import ConfigError
from terminal_sim_ros.core.limits import check_sweep_cases

if TYPE_CHECKING:
    from terminal_sim_ros.study.monte_carlo import MonteCarloSpec

SCHEMA_VERSION = 1
DEG = math.pi / 180.0
TECHNIQUES = ('crab', 'wing_low')
AXES = ('approach_speed_mps', 'crosswind_mps')
DESIGNS = ('grid', 'monte_carlo')


@dataclass(frozen=True, slots=True)
class SweepSpec:
    """A validated sweep.

    Attributes:
        name: sweep name.
        source: the sweep file.
        description: free text.
        base_scenario: path of the base scenario file.
        start_technique: trim technique of the start (crab or wing_low).
        wind_from_rad: direction the crosswind blows from, relative to the runway (rad).
        approach_speeds_mps: grid values of the approach speed (m/s).
        crosswinds_mps: grid values of the steady crosswind speed (m/s).
    """

    name: str
    source: str
    description: str
    base_scenario: str
    start_technique: str
    wind_from_rad: float
    approach_speeds_mps: tuple[float, ...]
    crosswinds_mps: tuple[float, ...]


def _axis(sec: Section, key: str, *, min_value: float, max_value: float
          ) -> tuple[float, ...]:
    values = sec.get_list(key)
    if not values:
        raise sec.error(key, 'expected at least one value')
    out = tuple(sec.check_float(f'{key}[{i}]', v, min_value=min_value, max_value=max_value)
                for i, v in enumerate(values))
    if len(set(out)) != len(out):
        raise sec.error(key, 'values must be distinct')
    return out


def load_sweep(path_or_name: str | Path) -> SweepSpec | MonteCarloSpec:
    """Load and validate a sweep by file path or shipped name (``config/sweeps``)."""
    path = resolve_data_file(path_or_name, 'sweeps')
    sec = load_versioned(path, SCHEMA_VERSION)
    name = sec.get_str('name')
    description = sec.get_str('description', '')
    base_name = sec.get_str('base_scenario')
    try:
        base = resolve_data_file(base_name, 'scenarios', relative_to=path.parent)
    except ConfigError as err:
        raise sec.error('base_scenario', err.problem) from None
    technique = sec.get_str('start_technique', 'crab', choices=TECHNIQUES)
    if sec.get_str('design', 'grid', choices=DESIGNS) == 'monte_carlo':
        from terminal_sim_ros.study.monte_carlo import load_monte_carlo
        return load_monte_carlo(sec, name=name, source=str(path), description=description,
                                base_scenario=str(base.resolve()), start_technique=technique)
    wind = sec.get_section('wind', {})
    from_rad = wind.get_float('from_relative_deg', -90.0, min_value=-180.0,
                              max_value=180.0) * DEG
    wind.done()
    grid = sec.get_section('grid')
    speeds = _axis(grid, 'approach_speed_mps', min_value=10.0, max_value=120.0)
    crosswinds = _axis(grid, 'crosswind_mps', min_value=0.0, max_value=40.0)
    grid.done()
    check_sweep_cases(str(path), 'grid', len(speeds) * len(crosswinds))
    sec.done()
    return SweepSpec(name, str(path), description, str(base.resolve()), technique, from_rad,
                     speeds, crosswinds)


FINGERPRINT_OMITS = ('source', 'description')
"""Spec fields outside a study's fingerprint: where the file lies and its free text do not
change a case's result."""


def fingerprint(spec: SweepSpec | MonteCarloSpec) -> str:
    """The SHA-256 (hex) of a spec's content: its design and every field that shapes a case
    (name, base scenario file content, technique, grid values or sampled distributions,
    seed), in a canonical JSON form (sorted keys, floats written exactly). Two loads of one
    file, or of a copy elsewhere, give the same fingerprint; any change to a value gives
    another."""
    content = {k: v for k, v in asdict(spec).items() if k not in FINGERPRINT_OMITS}
    # the base scenario by its content: a copy elsewhere is the same base, an edit is not
    try:
        content['base_scenario'] = hashlib.sha256(Path(spec.base_scenario).read_bytes()
                                                  ).hexdigest()
    except OSError as err:
        raise ConfigError(spec.source, 'base_scenario', f'cannot read {spec.base_scenario} '
                          f'({err.strerror})') from None
    content['design'] = type(spec).__name__
    text = json.dumps(content, sort_keys=True, separators=(',', ':'), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()

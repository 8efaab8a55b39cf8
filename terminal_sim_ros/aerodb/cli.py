"""``terminal-sim aero build`` and ``terminal-sim aero plot``.

Wiring (in ``terminal_sim_ros/cli.py``, ``build_parser``)::

    from terminal_sim_ros.aerodb.cli import add_aero_subcommands
    add_aero_subcommands(sub)      # sub = parser.add_subparsers(...)

Each subcommand sets ``func``; it returns the exit code (0) and raises
:class:`~terminal_sim_ros.core.errors.TerminalSimError` (ConfigError) on bad input, which the
main entry point prints as one line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from terminal_sim_ros.core.errors import ConfigError
from terminal_sim_ros.core.limits import MAX_WORKERS


def _jobs(value: str) -> int:
    try:
        n = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f'not an integer: {value!r}') from None
    if not 1 <= n <= MAX_WORKERS:
        raise argparse.ArgumentTypeError(f'must be between 1 and {MAX_WORKERS}: {value!r}')
    return n


def add_aero_subcommands(subparsers: Any) -> None:
    """Add ``aero build`` and ``aero plot`` to a ``terminal-sim`` subparsers object."""
    aero = subparsers.add_parser(
        'aero', help='aerodynamic-database tool (vortex lattice with ground image)',
        description='Build an aerodynamic database from an airplane geometry (vortex lattice '
                    'with a ground image plus classic corrections), or plot one.')
    sub = aero.add_subparsers(dest='aero_command', required=True)
    b = sub.add_parser('build', help='build a database from a geometry file',
                       description='Sweep alpha, flap, control deflections, Mach and h/b '
                                   "over the geometry's grids and write the database.")
    b.add_argument('geometry', help='geometry YAML file, or an airplane name of a shipped '
                   'one (config/aircraft/<name>_geometry.yaml)')
    b.add_argument('--out', required=True, help='database file to write')
    b.add_argument('--jobs', type=_jobs, default=None,
                   help='worker processes (default: one per core)')
    b.add_argument('--quiet', action='store_true', help='no progress bar')
    b.set_defaults(func=cmd_aero_build)
    p = sub.add_parser('plot', help='plot a database',
                       description='PNG plots of the coefficients against alpha and h/b.')
    p.add_argument('database', help='aero database YAML file, or a shipped name')
    p.add_argument('--out', required=True, help='directory for the PNG files')
    p.set_defaults(func=cmd_aero_plot)


def cmd_aero_build(args: argparse.Namespace) -> int:
    """Build and write a database."""
    from terminal_sim_ros.aerodb.build import build_from_file, default_jobs, text_progress
    from terminal_sim_ros.aerodb.geometry import resolve_geometry
    path = resolve_geometry(args.geometry)
    out = Path(args.out)
    if out.parent and not out.parent.is_dir():
        raise ConfigError(str(out), '', 'the output directory does not exist')
    jobs = args.jobs if args.jobs is not None else default_jobs()
    try:
        res = build_from_file(path, out, jobs, None if args.quiet else text_progress())
    except KeyboardInterrupt:
        if not args.quiet:
            sys.stderr.write('\n')         # the progress bar's line ends before the message
        raise
    print(f'wrote {out}: {len(res.database.terms)} terms, {res.lattice_panels} horseshoes, '
          f'built in {res.seconds:.1f} s with {jobs} job(s)')
    return 0


def cmd_aero_plot(args: argparse.Namespace) -> int:
    """Plot a database into a directory."""
    from terminal_sim_ros.aerodb.plots import plot_database
    from terminal_sim_ros.core.aero import load_aero_database
    from terminal_sim_ros.core.aircraft import resolve_data_file
    db = load_aero_database(resolve_data_file(args.database, 'aircraft'))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    files = plot_database(db, out)
    sys.stdout.write(''.join(f'{f}\n' for f in files))
    return 0

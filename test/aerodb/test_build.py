"""The database build, its file, the command line and the geometry validation.

Uses the coarse test airplane (test/aerodb/data/tiny_geometry.yaml), which builds in well
under a second: the written file loads with the core's loader and evaluates to the built
database; one and two worker processes give the same tables; the build is deterministic;
the ground points where the airplane would touch the ground hold the last valid increment;
``aero build`` and ``aero plot`` work from the command line and refuse bad input with a
ConfigError naming the file and the key.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from terminal_sim_ros.aerodb.build import build_database, fill_invalid, run_sweep, write_database
from terminal_sim_ros.aerodb.cli import add_aero_subcommands
from terminal_sim_ros.aerodb.geometry import load_geometry
from terminal_sim_ros.core.aero import load_aero_database
from terminal_sim_ros.core.errors import ConfigError

from aerodb_helpers import TINY_GEOMETRY

DEG = math.pi / 180.0


@pytest.fixture(scope='module')
def tiny():
    return load_geometry(TINY_GEOMETRY)


@pytest.fixture(scope='module')
def built(tiny):
    return build_database(tiny, jobs=1)


def _parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog='terminal-sim')
    add_aero_subcommands(parser.add_subparsers(dest='command', required=True))
    return parser.parse_args(argv)


def test_written_file_loads_and_matches(built, tmp_path: Path) -> None:
    path = tmp_path / 'tiny_aero.yaml'
    write_database(built.database, path)
    db = load_aero_database(path)
    assert [t.name for t in db.terms] == [t.name for t in built.database.terms]
    for a, b in zip(db.terms, built.database.terms):
        assert a.table.axes == b.table.axes
        np.testing.assert_allclose(a.table.values, b.table.values, atol=1e-8)
    point = dict(alpha_rad=0.07, flap_rad=0.2, hb=0.2, mach=0.12, elevator_rad=-0.1,
                 aileron_rad=0.05, rudder_rad=0.03, beta_rad=0.02, phat=0.01, qhat=0.01,
                 rhat=-0.01)
    for k, v in db.evaluate(**point).items():
        assert v == pytest.approx(built.database.evaluate(**point)[k], abs=1e-7), k
    assert db.reference.hb_free_air == 10.0
    assert 'sha256' in db.provenance['inputs']


def test_build_is_deterministic_and_jobs_do_not_matter(tiny, built) -> None:
    again = build_database(tiny, jobs=2)
    for a, b in zip(built.database.terms, again.database.terms):
        np.testing.assert_array_equal(a.table.values, b.table.values)


def test_points_touching_the_ground_hold_the_ground_increment(tiny) -> None:
    """At h/b 0.1 the tail of the tiny Navion reaches the ground above about 13 deg: those
    solves are invalid and get free air plus the last valid ground increment."""
    raw = run_sweep(tiny, jobs=1)
    assert not raw.valid[0, 0].all() and raw.valid[1:].all()
    res, n = fill_invalid(raw)
    assert n == int((~raw.valid).sum())
    last = int(np.nonzero(raw.valid[0, 0])[0][-1])
    for ia in np.nonzero(~raw.valid[0, 0])[0]:
        inc = res.coefficients[0, 0, ia] - res.coefficients[-1, 0, ia]
        np.testing.assert_allclose(inc, res.coefficients[0, 0, last]
                                   - res.coefficients[-1, 0, last])


def test_database_has_no_lateral_terms_at_zero_sideslip(built) -> None:
    c = built.database.evaluate(alpha_rad=0.1, flap_rad=0.5, hb=0.1, mach=0.1,
                                elevator_rad=-0.2)
    for k in ('CY', 'Cl', 'Cn'):
        assert abs(c[k]) < 1e-9, k


def test_cli_build_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'db.yaml'
    args = _parse(['aero', 'build', str(TINY_GEOMETRY), '--out', str(out), '--jobs', '1'])
    assert args.func(args) == 0
    captured = capsys.readouterr()
    assert 'wrote' in captured.out and 'columns' in captured.err   # the progress bar
    assert load_aero_database(out).name == 'tiny_vlm'
    pytest.importorskip('matplotlib')
    plots = tmp_path / 'plots'
    args = _parse(['aero', 'plot', str(out), '--out', str(plots)])
    assert args.func(args) == 0
    files = sorted(plots.glob('*.png'))
    assert len(files) >= 9
    for f in files:
        assert f.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and f.stat().st_size > 10_000


def test_cli_refuses_a_missing_geometry(tmp_path: Path) -> None:
    args = _parse(['aero', 'build', str(tmp_path / 'nope.yaml'), '--out',
                   str(tmp_path / 'db.yaml')])
    with pytest.raises(ConfigError, match='no such geometry'):
        args.func(args)


def test_cli_refuses_bad_jobs() -> None:
    with pytest.raises(SystemExit):
        _parse(['aero', 'build', 'navion', '--out', 'x.yaml', '--jobs', '0'])


def _edited(tmp_path: Path, edit) -> Path:
    data = yaml.safe_load(TINY_GEOMETRY.read_text(encoding='utf-8'))
    edit(data)
    path = tmp_path / 'edited.yaml'
    path.write_text(yaml.safe_dump(data), encoding='utf-8')
    return path


@pytest.mark.parametrize('edit, key', [
    (lambda d: d['surfaces']['wing'].update(chrod_m=1.0), 'surfaces.wing.chrod_m'),
    (lambda d: d['surfaces']['wing']['panels'].update(spanwise=0),
     'surfaces.wing.panels.spanwise'),
    (lambda d: d['controls']['aileron'].update(span_m=[4.0, 3.0]), 'controls.aileron.span_m'),
    (lambda d: d['controls'].update(spoiler=d['controls']['flap']), 'controls.spoiler'),
    (lambda d: d['sweep'].update(hb=[0.3, 0.1]), 'sweep.hb'),
    (lambda d: d['sweep'].update(mach=[0.1, 0.9]), 'sweep.mach'),
    (lambda d: d['body']['stations'].update(half_width_m=[0.1]), 'body.stations.half_width_m'),
    (lambda d: d['surfaces']['wing'].update(camber='naca44150'), 'surfaces.wing.camber'),
    (lambda d: d['controls']['flap']['effectiveness'].update(factor=[1.2] * 6),
     'controls.flap.effectiveness.factor'),
])
def test_bad_geometry_names_file_and_key(tmp_path: Path, edit, key: str) -> None:
    path = _edited(tmp_path, edit)
    with pytest.raises(ConfigError) as err:
        load_geometry(path)
    assert err.value.source == str(path)
    assert err.value.key == key, str(err.value)

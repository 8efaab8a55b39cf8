"""The parsed-YAML cache of the data files (``core/yaml_cache.py``): a stored parse is used,
and a changed file, a corrupt entry, a bad file or an unusable cache directory never gives a
different answer than parsing the file."""

from __future__ import annotations

import marshal
from pathlib import Path

import numpy as np
import pytest
import yaml

from terminal_sim_ros.core import yaml_cache
from terminal_sim_ros.core.aero import AeroDatabase, _read_aero_database
from terminal_sim_ros.core.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'aircraft'

_DOC = {
    'schema_version': 1,
    'name': 'tiny',
    'reference': {'area_m2': 1.0, 'span_m': 2.0, 'chord_m': 0.5,
                  'moment_reference_m': [0.0, 0.0, 0.0]},
    'terms': [{'coefficient': 'CL', 'name': 'CL_alpha', 'multiplier': 'one',
               'axes': ['alpha_rad'], 'breakpoints': {'alpha_rad': [-0.2, 0.0, 0.2]},
               'values': [-0.8, 0.0, 0.8]}],
}


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache directory of this test only."""
    path = tmp_path / 'cache'
    monkeypatch.setenv('TERMINAL_SIM_CACHE_DIR', str(path))
    return path


def _write(path: Path, doc: dict) -> Path:
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding='utf-8')
    return path


def _entry(path: Path) -> Path:
    entry = yaml_cache.entry_path(path.read_bytes(), 1)
    assert entry is not None
    return entry


def _same(a: AeroDatabase, b: AeroDatabase) -> None:
    assert (a.name, a.description, a.reference, dict(a.provenance)) == \
        (b.name, b.description, b.reference, dict(b.provenance))
    assert len(a.terms) == len(b.terms)
    for s, t in zip(a.terms, b.terms, strict=True):
        assert (s.coefficient, s.name, s.multiplier, s.table.axes) == \
            (t.coefficient, t.name, t.multiplier, t.table.axes)
        assert all(np.array_equal(p, q) for p, q in
                   zip(s.table.breakpoints, t.table.breakpoints, strict=True))
        assert np.array_equal(s.table.values, t.table.values)


@pytest.mark.parametrize('name', ['navion_vlm_aero.yaml', 'navion_classic_aero.yaml'])
def test_a_stored_parse_gives_the_database_of_a_fresh_parse(cache: Path, name: str) -> None:
    """The shipped databases through the cache equal their plain parse, table for table."""
    path = CONFIG / name
    fresh = _read_aero_database(path)               # parses, stores
    assert _entry(path).is_file()
    _same(_read_aero_database(path), fresh)         # from the entry


def test_the_stored_entry_is_what_is_read(cache: Path, tmp_path: Path) -> None:
    """A second read takes the stored objects (an entry edited in place shows), and a file
    changed by one character misses the entry and is parsed afresh."""
    path = _write(tmp_path / 'db.yaml', _DOC)
    assert _read_aero_database(path).name == 'tiny'
    entry = _entry(path)
    entry.write_bytes(marshal.dumps({**_DOC, 'name': 'from the cache'}))
    assert _read_aero_database(path).name == 'from the cache'
    path.write_text(path.read_text(encoding='utf-8').replace('tiny', 'tinx'), encoding='utf-8')
    assert _entry(path) != entry
    assert _read_aero_database(path).name == 'tinx'


@pytest.mark.parametrize('content', [b'', b'\x00garbage', marshal.dumps([1, 2, 3])])
def test_a_corrupt_entry_is_parsed_again_and_replaced(cache: Path, tmp_path: Path,
                                                      content: bytes) -> None:
    path = _write(tmp_path / 'db.yaml', _DOC)
    _read_aero_database(path)
    entry = _entry(path)
    entry.write_bytes(content)
    assert _read_aero_database(path).evaluate(alpha_rad=0.1)['CL'] == pytest.approx(0.4)
    assert marshal.loads(entry.read_bytes()) == _DOC


def test_a_bad_file_is_the_same_error_every_time(cache: Path, tmp_path: Path) -> None:
    """Not YAML: never stored. Valid YAML with a bad key: stored parse, same error again."""
    bad_yaml = tmp_path / 'bad.yaml'
    bad_yaml.write_text('name: [unclosed\n', encoding='utf-8')
    bad_key = _write(tmp_path / 'key.yaml', {**_DOC, 'colour': 'red'})
    for _ in range(2):
        with pytest.raises(ConfigError, match='not valid YAML'):
            _read_aero_database(bad_yaml)
        with pytest.raises(ConfigError) as err:
            _read_aero_database(bad_key)
        assert (err.value.source, err.value.key) == (str(bad_key), 'colour')
    assert not _entry(bad_yaml).exists()
    assert _entry(bad_key).is_file()


def test_an_unusable_or_switched_off_cache_is_no_error(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    path = _write(tmp_path / 'db.yaml', _DOC)
    blocker = tmp_path / 'a_file'
    blocker.write_text('not a directory', encoding='utf-8')
    monkeypatch.setenv('TERMINAL_SIM_CACHE_DIR', str(blocker / 'cache'))
    assert _read_aero_database(path).name == 'tiny'
    monkeypatch.setenv('TERMINAL_SIM_CACHE_DIR', '')
    assert yaml_cache.entry_path(path.read_bytes(), 1) is None
    assert _read_aero_database(path).name == 'tiny'
    assert sorted(p.name for p in tmp_path.iterdir()) == ['a_file', 'db.yaml']

"""The data-file reader refuses bad files with one line naming the file (core/config.py).

Each case runs the real command (``terminal_sim_ros.cli.main``) on a file made bad in one
way, and checks the exit code 2 and the one line on stderr; the good shipped files still
load (navion.yaml uses three aliases)."""

from __future__ import annotations

import resource
import time
from pathlib import Path

import pytest

from terminal_sim_ros.cli import main
from terminal_sim_ros.core.aero import load_aero_database
from terminal_sim_ros.core.aircraft import load_aircraft
from terminal_sim_ros.core.config import (
    MAX_EXPANDED_NODES,
    MAX_FILE_BYTES,
    load_yaml,
    parse_yaml,
)
from terminal_sim_ros.core.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / 'config'
VLM = CONFIG / 'aircraft' / 'navion_vlm_aero.yaml'


def _one_error_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('terminal-sim: error: '), err
    assert 'Traceback' not in err
    return lines[0]


def _commands(path: Path, out: Path) -> dict[str, list[str]]:
    """A command of every loader, each reading ``path`` as its data file."""
    return {
        'scenario': ['sim', str(path)],
        'aircraft': ['trim', '--aircraft', str(path), '--airspeed-mps', '40', '--gamma-deg',
                     '0', '--altitude-m', '100'],
        'aero': ['trim', '--aircraft', 'navion', '--aero', str(path), '--airspeed-mps', '40',
                 '--gamma-deg', '0', '--altitude-m', '100'],
        'geometry': ['aero', 'build', str(path), '--out', str(out / 'db.yaml'), '--quiet'],
        'sweep': ['sweep', str(path), '--out', str(out / 'sweep'), '--workers', '1'],
        'aero plot': ['aero', 'plot', str(path), '--out', str(out / 'plots')],
    }


@pytest.mark.parametrize('content', [b'name: caf\xe9\n', b'\x00\x01\xff\xfe binary',
                                     b'schema_version: 1\nname: \x80\n'],
                         ids=['latin-1', 'binary', 'stray-continuation-byte'])
@pytest.mark.parametrize('kind', list(_commands(Path('x'), Path('x'))))
def test_non_utf8_file_is_one_line_with_the_offset(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str, content: bytes) -> None:
    bad = tmp_path / 'bad.yaml'
    bad.write_bytes(content)
    line = _one_error_line(capsys, _commands(bad, tmp_path)[kind])
    offset = next(i for i in range(len(content)) if content[i] >= 0x80) if kind else 0
    assert f'{bad}: not UTF-8 text' in line
    if b'\x00' not in content:
        assert f'at offset {offset} ' in line
    assert not (tmp_path / 'db.yaml').exists() and not (tmp_path / 'sweep').exists()


def test_duplicate_key_names_the_key_and_both_lines(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    text = (CONFIG / 'scenarios' / 'crosswind_8mps.yaml').read_text(encoding='utf-8')
    assert '\nname: crosswind_8mps\n' in text
    bad = tmp_path / 'dup.yaml'
    bad.write_text(text + 'name: other\n', encoding='utf-8')
    first = text.splitlines().index('name: crosswind_8mps') + 1
    last = len(text.splitlines()) + 1
    line = _one_error_line(capsys, ['sim', str(bad)])
    assert line == (f'terminal-sim: error: {bad}: name: key given twice (lines {first} and '
                    f'{last})')


def test_nested_duplicate_key(tmp_path: Path) -> None:
    bad = tmp_path / 'dup.yaml'
    bad.write_text('a:\n  b: 1\n  c: 2\n  b: 3\n', encoding='utf-8')
    with pytest.raises(ConfigError, match=r'b: key given twice \(lines 2 and 4\)'):
        load_yaml(bad)


def _laughs(levels: int) -> bytes:
    lines = ['l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1]']
    for i in range(1, levels):
        lines.append(f'l{i}: &l{i} [' + ', '.join([f'*l{i - 1}'] * 9) + ']')
    return ('\n'.join(lines) + '\n').encode()


def test_alias_bomb_refused_quickly_within_memory(tmp_path: Path) -> None:
    """Nine levels of nine aliases: 3.9e8 nodes from 1 kB; refused before anything walks
    the expanded tree (a tenth of a second, and under 200 MB more of memory)."""
    bad = tmp_path / 'aero.yaml'
    bad.write_bytes(b'schema_version: 1\n' + _laughs(9))
    assert len(bad.read_bytes()) < 2048
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=f'expand to more than {MAX_EXPANDED_NODES:,} nodes'):
        load_aero_database(bad)
    assert time.perf_counter() - t0 < 2.0
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0 < 200_000   # kB


def test_aliases_below_the_limit_and_the_shipped_aliases_load() -> None:
    data = parse_yaml('x', _laughs(6).decode())     # 9**6 = 531441 scalars
    assert len(data['l5']) == 9
    ac = load_aircraft('navion')                     # three aliases in the gear legs
    left, right = ac.legs[1], ac.legs[2]                # the main legs share the anchors
    assert (left.stroke_m, left.gas_preload_n) == (right.stroke_m, right.gas_preload_n)


@pytest.mark.parametrize('text, problem', [
    ('a: &x [1, *x]\n', 'a YAML alias contains itself'),
    ('a: ' + '[' * 100 + ']' * 100 + '\n', 'nested deeper than 64 levels'),
    ('a: !!timestamp 2020-13-45\n', 'not valid YAML (ValueError: month must be in 1..12)'),
    ('a: ' + '9' * 5000 + '\n', 'not valid YAML (ValueError: Exceeds the limit'),
    ('a: [1, 2\n', 'not valid YAML at line 2'),
    ('a: !!python/object:os.system {}\n', 'not valid YAML'),
])
def test_malformed_yaml_is_a_config_error(text: str, problem: str) -> None:
    with pytest.raises(ConfigError) as err:
        parse_yaml('f.yaml', text)
    assert str(err.value).startswith(f'f.yaml: {problem}')


def test_size_limit_and_special_files(tmp_path: Path) -> None:
    big = tmp_path / 'big.yaml'
    big.write_bytes(b'# ' + b'x' * MAX_FILE_BYTES + b'\n')
    with pytest.raises(ConfigError, match='larger than the 16 MiB a data file may have'):
        load_yaml(big)
    with pytest.raises(ConfigError, match='/dev/zero: not a regular file'):
        load_aero_database('/dev/zero')
    with pytest.raises(ConfigError, match='cannot read file'):
        load_yaml(tmp_path)
    assert VLM.stat().st_size * 20 < MAX_FILE_BYTES      # ample room for the largest shipped


def _cut_after_term(n: int) -> str:
    """The lattice database cut at the start of its term ``n`` (0-based)."""
    lines = VLM.read_text(encoding='utf-8').splitlines(keepends=True)
    starts = [i for i, ln in enumerate(lines) if ln.startswith('- coefficient:')]
    assert len(starts) == 27
    return ''.join(lines[:starts[n]])


def test_database_cut_at_a_term_boundary_is_refused(tmp_path: Path) -> None:
    cut = tmp_path / 'cut.yaml'
    cut.write_text(_cut_after_term(21), encoding='utf-8')
    with pytest.raises(ConfigError, match='terms: 21 terms where term_count says 27: the file '
                       'is incomplete'):
        load_aero_database(cut)
    # without its term_count (a database written before it), the missing terms are named
    cut.write_text(_cut_after_term(21).replace('term_count: 27\n', ''), encoding='utf-8')
    with pytest.raises(ConfigError) as err:
        load_aero_database(cut)
    assert str(err.value) == (f'{cut}: terms: incomplete for an airplane (it has control '
                              'terms): no term of Cn on beta_rad, Cn on rhat, Cm on '
                              'elevator_rad, Cn on rudder_rad')
    cut.write_text(_cut_after_term(26).replace('term_count: 27\n', ''), encoding='utf-8')
    with pytest.raises(ConfigError, match='no term of Cn on rudder_rad$'):
        load_aero_database(cut)


def test_database_cut_trims_with_one_line(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    cut = tmp_path / 'cut.yaml'
    cut.write_text(_cut_after_term(21), encoding='utf-8')
    line = _one_error_line(capsys, ['trim', '--aircraft', 'navion', '--aero', str(cut),
                                    '--airspeed-mps', '40', '--gamma-deg', '0',
                                    '--altitude-m', '100'])
    assert 'the file is incomplete' in line


def test_shipped_databases_declare_their_term_count() -> None:
    for name, count in (('navion_vlm', 27), ('navion_classic', 20), ('navion_linear', 22)):
        path = CONFIG / 'aircraft' / f'{name}_aero.yaml'
        assert f'\nterm_count: {count}\n' in path.read_text(encoding='utf-8')
        assert len(load_aero_database(path).terms) == count


def test_what_the_fuzzing_found(tmp_path: Path) -> None:
    """Three tracebacks the mutation fuzzing (test_fuzz_loaders.py) found: PyYAML's
    AttributeError on a timestamp tag over a non-date, OverflowError on an integer beyond
    the float range, and ENAMETOOLONG on a data file name of 300 characters."""
    with pytest.raises(ConfigError, match="not valid YAML \\(AttributeError"):
        parse_yaml('f.yaml', 'a: !!timestamp x\n')
    big = tmp_path / 'ac.yaml'
    text = (CONFIG / 'scenarios' / 'crosswind_8mps.yaml').read_text(encoding='utf-8')
    big.write_text(text.replace('height_m: 30.0', 'height_m: ' + '9' * 400), encoding='utf-8')
    from terminal_sim_ros.scenario import load_scenario
    with pytest.raises(ConfigError, match='initial.height_m: expected a finite number'):
        load_scenario(big)
    long_name = tmp_path / 'long.yaml'
    long_name.write_text(text.replace('aircraft: navion', 'aircraft: ' + 'x' * 300),
                         encoding='utf-8')
    with pytest.raises(ConfigError, match='aircraft: no such aircraft file'):
        load_scenario(long_name)

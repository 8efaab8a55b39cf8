"""Seeded mutation fuzz of the bag reader and ``terminal-sim analyze``.

A real bag (the 8 m/s crosswind landing, ``terminal-sim sim crosswind_8mps --duration-s 1
--bag OUT`` with small chunks, so that one chunk is a small part of it) is mutated:
flipped bytes, zeroed ranges, truncations at random offsets, a chunk repeated or removed,
``metadata.yaml`` edited, zero-length files. Every mutant is analysed in-process
(:func:`terminal_sim_ros.analysis.from_bag.analyze_bag`, what ``analyze`` runs; one in
fifty also through the command's ``main``) and must end in one of three ways:

- an error of ours (``TerminalSimError``: one line, exit 2);
- an incomplete analysis (exit 1) that names what is missing;
- a complete analysis (exit 0) whose numbers are exactly those of the original bag.

A complete analysis with other numbers would be a silent wrong answer. Where the damage is
in a part the analysis does not read (a chunk's time range in its header, a QoS profile,
the summary when the data section is whole), exit 0 with the original numbers is right;
where a mutation removes messages for certain (a truncation before the data end record, a
removed chunk), exit 0 is wrong even with the original numbers. Any other exception, or a
mutant that takes longer than ``HANG_S``, fails. Every JSON the command prints parses with
``NaN`` and ``Infinity`` refused.
"""

from __future__ import annotations

import contextlib
import json
import random
import re
import signal
import time
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import pytest
from mcap.reader import make_reader

from terminal_sim_ros.analysis.from_bag import BagAnalysis, analyze_bag
from terminal_sim_ros.bag.offline import write_run_bag
from terminal_sim_ros.cli import main
from terminal_sim_ros.core.errors import TerminalSimError
from terminal_sim_ros.jsonout import dumps
from terminal_sim_ros.runner import run_scenario
from terminal_sim_ros.scenario import load_scenario

SEED = 20261224
MUTANTS = 2000
HANG_S = 120.0
"""A mutant read longer than this is a hang (a clean read takes about 20 ms)."""
CHUNK_BYTES = 4096


class Hang(Exception):
    """Raised by the alarm when a mutant takes longer than HANG_S."""


@dataclass(frozen=True)
class Original:
    mcap: bytes
    meta: str
    name: str                       # the .mcap file name in the bag directory
    chunks: tuple[tuple[int, int], ...]   # (start, end) byte span of each chunk record
    data_end: int                  # offset of the data end record
    numbers: dict[str, Any]


@pytest.fixture(scope='module')
def original(tmp_path_factory: pytest.TempPathFactory) -> Original:
    result = run_scenario(load_scenario('crosswind_8mps'), duration_s=1.0)
    info = write_run_bag(result, tmp_path_factory.mktemp('fuzz') / 'orig',
                         chunk_size=CHUNK_BYTES)
    data = info.mcap_path.read_bytes()
    with info.mcap_path.open('rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunks = tuple((c.chunk_start_offset, c.chunk_start_offset + c.chunk_length)
                   for c in summary.chunk_indexes)
    assert len(chunks) >= 8, 'the fuzz needs a bag of several chunks'
    data_end = data.rfind(b'\x0f\x04\x00\x00\x00\x00\x00\x00\x00')
    res = analyze_bag(info.path)
    assert res.complete and res.analysis.samples == 51
    return Original(data, (info.path / 'metadata.yaml').read_text(), info.mcap_path.name,
                    chunks, data_end, _numbers(res))


def _numbers(res: BagAnalysis) -> dict[str, Any]:
    out = res.to_dict()
    out.pop('bag')
    return out


@contextlib.contextmanager
def bounded(seconds: float) -> Iterator[None]:
    def ring(signum: int, frame: FrameType | None) -> None:
        raise Hang(f'no answer in {seconds} s')
    old = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def _refuse(name: str) -> Any:
    raise ValueError(f'JSON holds {name}')


@dataclass
class Mutant:
    kind: str
    mcap: bytes | None             # None: no file
    meta: str | None               # None: no metadata.yaml
    loses_messages: bool           # messages are gone for certain: exit 0 is wrong
    via_dir: bool                  # read the directory (else the .mcap file alone)


def _flip(rng: random.Random, o: Original) -> Mutant:
    b = bytearray(o.mcap)
    for _ in range(rng.randint(1, 4)):
        b[rng.randrange(len(b))] ^= rng.randrange(1, 256)
    return Mutant('flip', bytes(b), o.meta, False, rng.random() < 0.2)


def _zero_range(rng: random.Random, o: Original) -> Mutant:
    b = bytearray(o.mcap)
    start = rng.randrange(len(b))
    n = rng.randint(16, 4096)
    b[start:start + n] = bytes(len(b[start:start + n]))
    return Mutant('zero range', bytes(b), o.meta, False, rng.random() < 0.2)


def _truncate(rng: random.Random, o: Original) -> Mutant:
    cut = rng.randrange(len(o.mcap))
    return Mutant('truncate', o.mcap[:cut], o.meta if rng.random() < 0.5 else None,
                  cut < o.data_end, rng.random() < 0.5)


def _dup_chunk(rng: random.Random, o: Original) -> Mutant:
    a, b = o.chunks[rng.randrange(len(o.chunks))]
    at = rng.choice([s for s, _ in o.chunks] + [o.data_end])
    return Mutant('repeat chunk', o.mcap[:at] + o.mcap[a:b] + o.mcap[at:], o.meta, False,
                  rng.random() < 0.5)


def _drop_chunk(rng: random.Random, o: Original) -> Mutant:
    a, b = o.chunks[rng.randrange(len(o.chunks))]
    return Mutant('remove chunk', o.mcap[:a] + o.mcap[b:], o.meta, True, rng.random() < 0.5)


def _edit_meta(rng: random.Random, o: Original) -> Mutant:
    lines = o.meta.splitlines(keepends=True)
    how = rng.randrange(5)
    if how == 0:                     # another number somewhere (a count, a time, a depth)
        nums = list(re.finditer(r'\d+', o.meta))
        m = nums[rng.randrange(len(nums))]
        meta = o.meta[:m.start()] + str(rng.choice([0, 1, int(m.group()) + 1,
                                                    int(m.group()) // 2, 10**12])) + \
            o.meta[m.end():]
    elif how == 1:                   # a line deleted
        k = rng.randrange(len(lines))
        meta = ''.join(lines[:k] + lines[k + 1:])
    elif how == 2:                   # a byte changed
        k = rng.randrange(len(o.meta))
        meta = o.meta[:k] + chr(rng.randrange(32, 127)) + o.meta[k + 1:]
    elif how == 3:                   # cut short
        meta = o.meta[:rng.randrange(len(o.meta))]
    else:                            # a topic renamed
        meta = o.meta.replace('/gear/left/wrench', '/gear/left/wrenchx', 1)
    return Mutant('edit metadata.yaml', o.mcap, meta, False, True)


def _zero_length(rng: random.Random, o: Original) -> Mutant:
    how = rng.randrange(4)
    return Mutant('zero-length file', b'' if how in (0, 2) else o.mcap,
                  '' if how in (1, 2) else (None if how == 3 else o.meta),
                  how in (0, 2), True)


KINDS = ((_flip, 30), (_zero_range, 8), (_truncate, 22), (_dup_chunk, 8), (_drop_chunk, 8),
         (_edit_meta, 18), (_zero_length, 6))


def mutants(o: Original, n: int, seed: int) -> Iterator[Mutant]:
    rng = random.Random(seed)
    makers = [k for k, _ in KINDS]
    weights = [w for _, w in KINDS]
    for _ in range(n):
        yield rng.choices(makers, weights)[0](rng, o)


def _write(m: Mutant, d: Path, name: str) -> Path:
    d.mkdir(exist_ok=True)
    for file, content in ((d / name, m.mcap), (d / 'metadata.yaml', m.meta)):
        if content is None:
            file.unlink(missing_ok=True)
        elif isinstance(content, bytes):
            file.write_bytes(content)
        else:
            file.write_text(content)
    return d if m.via_dir else d / name


def test_every_mutant_errs_or_says_what_is_missing(original: Original, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]
                                                   ) -> None:
    outcomes: Counter[str] = Counter()
    by_kind: Counter[tuple[str, str]] = Counter()
    slowest = 0.0
    t0 = time.perf_counter()
    for k, m in enumerate(mutants(original, MUTANTS, SEED)):
        path = _write(m, tmp_path / 'm', original.name)
        what = f'mutant {k} ({m.kind}, {"dir" if m.via_dir else "file"})'
        start = time.perf_counter()
        try:
            with bounded(HANG_S):
                res = analyze_bag(path)
        except TerminalSimError as err:
            outcome = 'error'
            assert '\n' not in str(err), what
        except Hang:
            pytest.fail(f'{what}: no answer in {HANG_S} s')
        else:
            text = dumps(res.to_dict())
            json.loads(text, parse_constant=_refuse)
            if res.complete:
                outcome = 'complete'
                assert not m.loses_messages, f'{what}: messages lost, yet complete'
                assert _numbers(res) == original.numbers, \
                    f'{what}: complete but the numbers differ (a silent wrong answer)'
            else:
                outcome = 'incomplete'
                assert res.missing, what
        slowest = max(slowest, time.perf_counter() - start)
        if k % 50 == 0:               # the command itself: exit code and printed JSON
            rc = main(['analyze', str(path), '--json'])
            out, err = capsys.readouterr()
            assert rc == {'error': 2, 'incomplete': 1, 'complete': 0}[outcome], what
            if rc == 2:
                assert err.count('\n') == 1 and err.startswith('terminal-sim: error: ')
            else:
                doc = json.loads(out, parse_constant=_refuse)
                assert doc['bag']['complete'] == (rc == 0), what
        outcomes[outcome] += 1
        by_kind[(m.kind, outcome)] += 1
    wall = time.perf_counter() - t0
    with capsys.disabled():
        print(f'\nbag fuzz: {MUTANTS} mutants (seed {SEED}) in {wall:.1f} s, slowest '
              f'{slowest * 1e3:.0f} ms: ' + ', '.join(f'{v} {k}' for k, v in
                                                   sorted(outcomes.items())))
        for (kind, outcome), v in sorted(by_kind.items()):
            print(f'  {kind:>20}: {outcome:>10} {v}')
    assert sum(outcomes.values()) == MUTANTS
    # every way of ending was seen: the fuzz reaches the reader's damage paths
    assert set(outcomes) == {'error', 'incomplete', 'complete'}


def test_a_spoofed_odometry_is_incomplete_and_valid_json(original: Original, tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]
                                                         ) -> None:
    """An odometry position of NaN (its chunk rewritten, CRC recomputed): exit 1, null in
    the JSON, the column named."""
    from terminal_sim_ros.bag.reader import read_raw_messages
    from terminal_sim_ros.bag.writer import BagWriter
    src = tmp_path / 'src'
    src.mkdir()
    (src / original.name).write_bytes(original.mcap)
    raw = read_raw_messages(src / original.name)
    nan = bytes.fromhex('000000000000f87f')       # a quiet NaN, little-endian float64
    out = tmp_path / 'spoofed'
    with BagWriter(out) as bag:
        for ch in raw.channels.values():
            bag.add_topic(ch.topic, ch.msgtype)
        for k, msg in enumerate(raw.messages):
            data = msg.data
            if msg.topic == '/aircraft/odom' and k % 7 == 0:
                # pose.pose.position.x: after the CDR header, the stamp, 'runway' and
                # 'base_link' (aligned to 8 bytes)
                at = data.index(b'base_link\x00') + 10
                at += -(at - 4) % 8
                data = data[:at] + nan + data[at + 8:]
            bag.write(msg.topic, data, msg.log_time_ns)
    assert main(['analyze', str(out), '--json']) == 1
    captured = capsys.readouterr()
    doc = json.loads(captured.out, parse_constant=_refuse)
    assert not doc['bag']['complete']
    assert any(line.startswith('x_rwy_m: ') and 'not finite' in line
               for line in doc['bag']['missing'])
    assert 'terminal-sim: incomplete: x_rwy_m' in captured.err

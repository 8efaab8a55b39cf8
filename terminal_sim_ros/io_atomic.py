"""Output files written whole or not at all.

Every file the product writes (aero databases, CSV and Parquet tables, PNG figures, JSON
summaries) goes through :func:`atomic_path`: the writer fills a temporary file in the same
directory (hidden, with the same suffix so a writer that goes by the suffix still can), which
is flushed to disk and renamed over the target only when complete. ``os.replace`` within a
directory is atomic on POSIX, so a reader sees the old file or the new one, never a part.

A failed write (a full disk, a file-size limit, no permission, Ctrl-C) removes the temporary
file and leaves any earlier target untouched; an OSError becomes a :class:`WriteError` that
names the target ("cannot write out.csv: No space left on device").
"""

from __future__ import annotations

import os
import re
import secrets
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

from terminal_sim_ros.core.errors import TerminalSimError


class WriteError(TerminalSimError):
    """An output file could not be written (the message names it and why)."""


def _temporary_name(path: Path) -> Path:
    return path.with_name(f'.{path.stem}.{os.getpid()}-{secrets.token_hex(4)}.tmp{path.suffix}')


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _cannot(path: Path, err: OSError) -> WriteError:
    # pyarrow's OSError reads 'Error writing bytes to file. Detail: [errno 27] File too large'
    code = err.errno or next((int(m) for m in re.findall(r'\[errno (\d+)\]', str(err))), 0)
    why = os.strerror(code) if code else (err.strerror or str(err))
    return WriteError(f'cannot write {path}: {why}')


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path for the caller to write ``path``'s content to; renamed to ``path``
    when the block ends without an exception, removed otherwise."""
    target = Path(path)
    tmp = _temporary_name(target)
    try:
        # created here (exclusive, the umask's mode) so no other file is ever overwritten
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        yield tmp
        _fsync(tmp)
        os.replace(tmp, target)
    except BaseException as err:
        try:
            tmp.unlink()
        except OSError:
            pass
        if isinstance(err, OSError):
            raise _cannot(target, err) from None
        raise


@contextmanager
def atomic_open(path: str | Path, mode: str = 'w', *, encoding: str | None = 'utf-8',
                newline: str | None = None) -> Iterator[IO]:  # type: ignore[type-arg]
    """An open file whose content replaces ``path`` when the block ends without an
    exception (``mode`` 'w' or 'wb')."""
    if mode not in ('w', 'wb'):
        raise ValueError(f'atomic_open writes a whole file (mode w or wb), not {mode!r}')
    with atomic_path(path) as tmp:
        if mode == 'wb':
            with open(tmp, 'wb') as f:
                yield f
        else:
            with open(tmp, 'w', encoding=encoding, newline=newline) as f:
                yield f


def write_text(path: str | Path, text: str, encoding: str = 'utf-8') -> None:
    """Write ``text`` to ``path`` whole or not at all."""
    with atomic_open(path, 'w', encoding=encoding) as f:
        f.write(text)


def write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` whole or not at all."""
    with atomic_open(path, 'wb') as f:
        f.write(data)


def write_with(path: str | Path, writer: Callable[[Path], object]) -> None:
    """Let ``writer`` (e.g. ``fig.savefig``, ``table.to_parquet``) write a temporary path
    that then replaces ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)

"""A cache of parsed YAML data files, keyed by their content, in the user's cache directory.

The lattice aero database is 0.6 MB of YAML (11,500 lines); PyYAML builds its Python
objects in Python even with the C parser, which makes parsing it the largest single cost of
reading a scenario. The parsed objects (plain dicts, lists, strings, numbers) are stored
with :mod:`marshal` under the digest of the file's bytes, the schema version, the
interpreter, PyYAML and the reading code of :mod:`terminal_sim_ros.core.config`, so any
change to the file or to how it is parsed misses the cache. Validation is not cached: it
runs on the parsed objects each time, as for a freshly parsed file.

The directory is ``$TERMINAL_SIM_CACHE_DIR`` if set (the empty string switches the cache
off), else ``$XDG_CACHE_HOME/terminal_sim_ros``, else ``~/.cache/terminal_sim_ros``. A
missing, unwritable or corrupt cache is never an error: the file is parsed as usual. Like
the compiled-code cache beside the sources, the files are trusted as the user's own
(marshal is not meant for data from others).
"""

from __future__ import annotations

import hashlib
import marshal
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import yaml

from terminal_sim_ros.core import config
from terminal_sim_ros.core.config import Section, load_versioned, read_data_bytes
from terminal_sim_ros.core.errors import ConfigError

_FORMAT = 1
"""Version of the cache entry layout; a change makes every stored entry miss."""

_reader_digest: str | None = None


def cache_dir() -> Path | None:
    """The cache directory, or None when the cache is switched off."""
    env = os.environ.get('TERMINAL_SIM_CACHE_DIR')
    if env is not None:
        return Path(env) if env else None
    base = os.environ.get('XDG_CACHE_HOME') or os.path.join(os.path.expanduser('~'), '.cache')
    return Path(base) / 'terminal_sim_ros'


def _reader() -> str:
    """Digest of what turns bytes into objects: interpreter, PyYAML, the config module."""
    global _reader_digest
    if _reader_digest is None:
        h = hashlib.blake2b(digest_size=16)
        h.update(f'{_FORMAT} {sys.version} {yaml.__version__} '
                 f'{getattr(yaml, "__with_libyaml__", False)}'.encode())
        try:
            h.update(Path(config.__file__).read_bytes())
        except (OSError, TypeError):
            h.update(b'no source')
        _reader_digest = h.hexdigest()
    return _reader_digest


def entry_path(content: bytes, schema_version: int) -> Path | None:
    """Where the parsed form of a file with these bytes is stored (None: cache off)."""
    base = cache_dir()
    if base is None:
        return None
    h = hashlib.blake2b(content, digest_size=16)
    h.update(f' {schema_version} {_reader()}'.encode())
    return base / f'yaml-{h.hexdigest()}.marshal'


def load_versioned_cached(path: str | Path, schema_version: int) -> Section:
    """:func:`~terminal_sim_ros.core.config.load_versioned`, parsing each content once.

    Bad files raise the same ConfigError as ``load_versioned`` (a bad file is never stored,
    so it is parsed, and reported, every time)."""
    try:
        content = read_data_bytes(path)                  # bounded, regular files only
    except ConfigError:
        return load_versioned(path, schema_version)      # reports the unreadable file
    entry = entry_path(content, schema_version)
    if entry is not None:
        data = _read_entry(entry)
        if data is not None:
            sec = Section(data, str(path), '')
            if sec.get_int('schema_version') == schema_version:
                return sec
    sec = load_versioned(path, schema_version)
    if entry is not None:
        _write_entry(entry, sec._data)
    return sec


def _read_entry(entry: Path) -> dict[str, Any] | None:
    try:
        data = marshal.loads(entry.read_bytes())
    except (OSError, ValueError, EOFError, TypeError):
        return None
    return data if isinstance(data, dict) else None


def _write_entry(entry: Path, data: Any) -> None:
    """Store atomically (a reader sees the whole entry or none); failures are ignored."""
    try:
        blob = marshal.dumps(data)
    except ValueError:                  # an object marshal cannot store (a YAML timestamp)
        return
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=entry.parent, prefix='.tmp-', suffix='.marshal')
        try:
            with os.fdopen(fd, 'wb') as f:
                f.write(blob)
            os.replace(tmp, entry)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError:
        pass

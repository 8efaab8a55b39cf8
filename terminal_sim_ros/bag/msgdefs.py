"""Message definitions as rosbag2 stores them, type hashes, and a rosbags typestore of them.

rosbag2 stores each channel's schema as the root type's ``.msg`` text followed by every
dependency's text (depth first, each dependency once, visited in sorted order), each after a
line of 80 ``=`` and a ``MSG: pkg/Type`` line (``LocalMessageDefinitionSource::get_full_text``
of ros2/rosbag2, ``rosbag2_cpp``). The texts and RIHS01 hashes come from
:mod:`terminal_sim_ros.bag.definitions`, generated from the Kilted message packages.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache, lru_cache
from typing import TYPE_CHECKING

from terminal_sim_ros.bag.definitions import MSG_TEXT, TYPE_HASH
from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.gen_definitions import dependencies

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

SEPARATOR = '=' * 80


def _text(type_name: str) -> str:
    try:
        return MSG_TEXT[type_name]
    except KeyError:
        raise BagError(f'no message definition for {type_name!r} (known: '
                       f'{sorted(MSG_TEXT)})') from None


def concatenate(type_name: str, text_of: Callable[[str], str]) -> str:
    """rosbag2's concatenation of ``type_name``'s definition with its dependencies, the
    ``.msg`` texts coming from ``text_of(pkg/msg/Type)``.
    """
    seen: set[str] = set()

    def rec(t: str) -> str:
        text = text_of(t)
        out = text
        for dep in dependencies(t, text):
            if dep not in seen:
                seen.add(dep)
                pkg, _, name = dep.split('/')
                out += f'\n{SEPARATOR}\nMSG: {pkg}/{name}\n' + rec(dep)
        return out

    return rec(type_name)


@cache
def full_msgdef(type_name: str) -> str:
    """The concatenated definition rosbag2 writes as the schema of ``type_name``, from the
    shipped texts.

    Args:
        type_name: ``pkg/msg/Type``, e.g. ``nav_msgs/msg/Odometry``.
    """
    return concatenate(type_name, _text)


def type_hash(type_name: str) -> str:
    """The RIHS01 type-description hash of ``type_name`` (``RIHS01_<64 hex>``)."""
    try:
        return TYPE_HASH[type_name]
    except KeyError:
        raise BagError(f'no type hash for {type_name!r}') from None


def known_types() -> tuple[str, ...]:
    """Every type with a definition here."""
    return tuple(MSG_TEXT)


@lru_cache(maxsize=1)
def typestore() -> Typestore:
    """A rosbags typestore holding exactly the definitions written into the bags."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    store = get_typestore(Stores.EMPTY)
    for t in MSG_TEXT:
        store.register(get_types_from_msg(full_msgdef(t), t))
    return store

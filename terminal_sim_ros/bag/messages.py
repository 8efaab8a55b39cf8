"""The contract's messages serialized to CDR, from the field values of the codecs.

:func:`terminal_sim_ros.interface.codecs.topic_fields` turns simulation rows into the field
values of every topic (re-exported here with :class:`Rows`); :class:`MessageEncoder` holds
the fixed CDR layout of each topic and serializes a whole series in one pass. The offline
runner passes a whole run's rows; a live node can pass its one current row and publish the
bytes (``Publisher.publish(bytes)``), so both emit identical messages.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy.typing as npt

from terminal_sim_ros.bag.cdr import FixedLayout
from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.msgdefs import typestore
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.interface.codecs import (
    Fields,
    Rows,
    leg_moment_arms_m,
    topic_fields,
)
from terminal_sim_ros.interface.frames import FRAME_BASE_LINK

__all__ = ['Fields', 'MessageEncoder', 'Rows', 'leg_moment_arms_m', 'string_message',
           'topic_fields']


class MessageEncoder:
    """The fixed CDR layouts of one airplane's topics.

    Args:
        specs: the topics (from :func:`terminal_sim_ros.interface.topics.contract`).
        leg_names, point_names: the airplane's legs and structure points.
    """

    def __init__(self, specs: tuple[T.TopicSpec, ...], leg_names: tuple[str, ...],
                 point_names: tuple[str, ...]) -> None:
        store = typestore()
        self.specs = {s.name: s for s in specs}
        self.layouts: dict[str, FixedLayout] = {}
        joints: Mapping[str, tuple[str, ...]] = {T.SURFACES: L.ACTUATOR_NAMES,
                                                 T.COMMAND: L.ACTUATOR_NAMES,
                                                 T.STRUTS: leg_names}
        for s in specs:
            if s.msgtype == 'std_msgs/msg/String':
                continue                       # variable text: serialized one by one
            strings: dict[str, str | tuple[str, ...]] = {}
            lengths: dict[str, int] = {}
            if s.msgtype == 'nav_msgs/msg/Odometry':
                strings = {'header.frame_id': s.frame_id, 'child_frame_id': FRAME_BASE_LINK}
            elif s.msgtype == 'sensor_msgs/msg/JointState':
                names = joints[s.name]
                strings = {'header.frame_id': s.frame_id, 'name': names}
                lengths = {'position': len(names)}
                if s.name == T.STRUTS:
                    lengths |= {'velocity': len(names), 'effort': len(names)}
            elif s.msgtype != 'rosgraph_msgs/msg/Clock':
                strings = {'header.frame_id': s.frame_id}
            self.layouts[s.name] = FixedLayout(store, s.msgtype, strings=strings,
                                               lengths=lengths)

    def encode(self, topic: str, n: int, fields: Mapping[str, npt.ArrayLike]) -> list[bytes]:
        """``n`` serialized messages of ``topic``."""
        try:
            layout = self.layouts[topic]
        except KeyError:
            raise BagError(f'{topic}: no fixed layout (have {sorted(self.layouts)})') from None
        return layout.encode_messages(n, fields)


def string_message(text: str) -> bytes:
    """A serialized std_msgs/String, zero-padded to a multiple of 4 bytes as Fast DDS sends
    it (so a live and an offline bag hold the same bytes)."""
    store = typestore()
    msg = store.types['std_msgs/msg/String'](data=text)
    raw = bytes(store.serialize_cdr(msg, 'std_msgs/msg/String'))
    return raw + bytes(-len(raw) % 4)

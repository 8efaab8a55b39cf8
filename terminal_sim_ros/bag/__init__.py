"""rosbag2-compatible MCAP bags, written from serialized messages and read into arrays.

- :mod:`terminal_sim_ros.interface.topics`: the topic contract (names, standard types,
  frames, offered QoS; :mod:`.topics` re-exports it).
- :mod:`.writer`: :class:`BagWriter`, the plain-``mcap`` writer fed CDR bytes (by the offline
  runner and the recorder node).
- :mod:`.messages` and :mod:`.cdr`: the contract's messages, from the field values of
  :mod:`terminal_sim_ros.interface.codecs`, serialized in one vectorised pass.
- :mod:`.offline`: :func:`write_run_bag`, the bag of an offline run.
- :mod:`.reader`: :func:`read_bag` and :func:`history_columns`, also for cut-off files.

``mcap`` and ``rosbags`` are imported only when a bag is written or read.
"""

from terminal_sim_ros.bag.errors import BagError
from terminal_sim_ros.bag.offline import BagInfo, write_run_bag
from terminal_sim_ros.bag.reader import BagData, TopicData, history_columns, read_bag
from terminal_sim_ros.bag.writer import BagWriter, check_output_path
from terminal_sim_ros.interface.topics import Qos, TopicSpec, contract

__all__ = ['BagData', 'BagError', 'BagInfo', 'BagWriter', 'Qos', 'TopicData', 'TopicSpec',
           'check_output_path', 'contract', 'history_columns', 'read_bag', 'write_run_bag']

"""The simulator's interface to the outside, ROS-free: frames, topics, messages, columns.

One package that the live nodes (:mod:`terminal_sim_ros.nodes`), the bags
(:mod:`terminal_sim_ros.bag`), the analysis (:mod:`terminal_sim_ros.analysis`) and the
session (:mod:`terminal_sim_ros.session`) share, so that a node, a bag written offline and a
bag read back agree by construction. It imports
no rclpy and no message package: messages are handled as plain field values.

Layers, each importing only the ones above it (and the core):

- :mod:`.errors`: :class:`~.errors.InterfaceError`, :class:`~.errors.DecodeError`;
- :mod:`.frames`: the one place frames flip (core runway frame and body FRD <-> ROS
  ``runway`` and ``base_link`` FLU, REP 103), quaternions;
- :mod:`.stamps`: simulation time as integer-nanosecond stamps and the step they name;
- :mod:`.topics`: the topic contract (names, relative names, standard types, frames, QoS);
- :mod:`.columns`: the named columns of a run and their units (``History.columns()``, the
  CSV of ``terminal-sim sim``, the columns of a bag read back);
- :mod:`.codecs`: the state as message field values and back, for every topic;
- :mod:`.commands`: the command vocabulary's limits and the filter every command passes
  (from the graph or from a Python controller).
"""

"""The topic contract, re-exported for the modules that import it from the bag package.

It is defined in :mod:`terminal_sim_ros.interface.topics`; nothing is defined here.
"""

from __future__ import annotations

from terminal_sim_ros.interface.topics import (
    ACCEL,
    AIRSPEED,
    CLEARANCE_PREFIX,
    CLOCK,
    COMMAND,
    DIAGNOSTICS,
    GLOBAL_TOPICS,
    INFINITE_NSEC,
    INFINITE_SEC,
    LATCHED_QOS,
    MODE,
    ODOM,
    SENSOR_QOS,
    STRUTS,
    SURFACES,
    WIND,
    WIND_RATE,
    WRENCH_PREFIX,
    WRENCH_SUFFIX,
    Durability,
    Qos,
    Reliability,
    TopicSpec,
    absolute,
    clearance_topic,
    contract,
    legs_in,
    points_in,
    relative,
    wrench_topic,
)

__all__ = ['ACCEL', 'AIRSPEED', 'CLEARANCE_PREFIX', 'CLOCK', 'COMMAND', 'DIAGNOSTICS',
           'GLOBAL_TOPICS', 'INFINITE_NSEC', 'INFINITE_SEC', 'LATCHED_QOS', 'MODE', 'ODOM',
           'SENSOR_QOS', 'STRUTS', 'SURFACES', 'WIND', 'WIND_RATE', 'WRENCH_PREFIX',
           'WRENCH_SUFFIX', 'Durability', 'Qos', 'Reliability', 'TopicSpec', 'absolute',
           'clearance_topic', 'contract', 'legs_in', 'points_in', 'relative', 'wrench_topic']

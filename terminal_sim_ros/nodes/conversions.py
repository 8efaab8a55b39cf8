"""Frame flips and stamps, re-exported for the nodes that import them from here.

The flips are defined in :mod:`terminal_sim_ros.interface.frames` (the one place frames
flip) and the stamps in :mod:`terminal_sim_ros.interface.stamps`; nothing is defined here.
"""

from __future__ import annotations

from terminal_sim_ros.interface.frames import (
    FRAME_BASE_LINK,
    FRAME_RUNWAY,
    dcm_from_quaternion,
    euler_rwy_from_quaternion,
    flu_from_frd,
    frd_from_flu,
    load_factor_body,
    quaternion_runway_from_base_link,
    quaternion_rwy_from_body,
    runway_from_rwy,
    runway_vector_from_base_link,
    rwy_from_runway,
    specific_force_flu_mps2,
)
from terminal_sim_ros.interface.stamps import (
    ns_from_sec_nanosec,
    sec_nanosec,
    stamp_ns,
    time_s,
)

__all__ = ['FRAME_BASE_LINK', 'FRAME_RUNWAY', 'dcm_from_quaternion',
           'euler_rwy_from_quaternion', 'flu_from_frd', 'frd_from_flu', 'load_factor_body',
           'ns_from_sec_nanosec', 'quaternion_runway_from_base_link', 'quaternion_rwy_from_body',
           'runway_from_rwy', 'runway_vector_from_base_link', 'rwy_from_runway', 'sec_nanosec',
           'specific_force_flu_mps2', 'stamp_ns', 'time_s']

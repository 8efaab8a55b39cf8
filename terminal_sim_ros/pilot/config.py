"""Pilot / autoland settings: frozen dataclasses, their validating loader, and packing.

The settings are the ``controls.pilot`` mapping of a scenario (``controls: {mode: autoland,
pilot: {...}}`` or ``mode: takeoff``). Every key is optional; the defaults fly the Navion.
The file gives angles in degrees (keys ``*_deg``, ``*_deg_s``), the dataclasses hold rad.
An example with every group::

    controls:
      mode: autoland                 # or takeoff
      pilot:
        crosswind: {technique: wing_low, max_sideslip_deg: 16.0, decrab_height_m: 1.2}
        approach: {speed_mps: 33.0, glide_path_deg: 3.0, aim_point_x_m: 150.0}
        flare: {time_constant_s: 3.0, touchdown_sink_mps: 0.3, float_speed_mps: 33.0}
        rollout: {brake: 1.0, brake_delay_s: 1.0, stop_speed_mps: 0.1}
        takeoff: {rotate_speed_mps: 28.0, climb_speed_mps: 36.0, abort_at_s: 20.0}
        gains: {pitch_per_rad: 2.0, roll_per_rad: 0.8, reference_airspeed_mps: 33.0}

:func:`pack_pilot` turns the settings, the airplane and the scenario into the flat float64
array the compiled law reads (layout in :mod:`terminal_sim_ros.pilot.layout`), including
what it derives from the airplane data: gear and wingtip geometry, control limits and the
steady-sideslip aileron and rudder per unit sideslip from the model's own derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.config import Section
from terminal_sim_ros.core.errors import ConfigError
from terminal_sim_ros.core.model import derivatives
from terminal_sim_ros.pilot import layout as P

if TYPE_CHECKING:
    from terminal_sim_ros.core.simulation import Simulation
    from terminal_sim_ros.core.trim import TrimResult
    from terminal_sim_ros.scenario import Scenario

Arr = npt.NDArray[np.float64]
DEG = math.pi / 180.0
TECHNIQUES = ('wing_low', 'crab')
MODES = ('autoland', 'takeoff')
RHO0_KGPM3 = 1.225


@dataclass(frozen=True, slots=True)
class Gains:
    """Inner-loop gains at the reference airspeed, scheduled with 1/dynamic pressure.

    Signs are handled by the law: a positive gain always opposes the error.
    """

    pitch_per_rad: float = 5.0             # elevator per rad of pitch error
    pitch_rate_s: float = 1.0              # elevator per rad/s of pitch rate
    pitch_integral_per_s: float = 4.0      # elevator per rad of pitch error per s
    roll_per_rad: float = 2.0              # aileron per rad of bank error
    roll_rate_s: float = 0.2              # aileron per rad/s of roll rate
    roll_integral_per_s: float = 1.0       # aileron per rad of bank error per s
    heading_per_rad: float = 1.5           # rudder per rad of heading error
    yaw_rate_s: float = 1.0                # rudder per rad/s of yaw rate
    heading_integral_per_s: float = 0.3    # rudder per rad of heading error per s
    reference_airspeed_mps: float = 33.0   # the gains hold at this airspeed (sea level)
    schedule_min: float = 0.4              # bounds of the q_ref / q gain factor
    schedule_max: float = 3.0
    # angle-of-attack protection in the air: the pitch command never asks for more than
    # this alpha (the lattice database reaches CLmax at 14 deg clean and 15 deg with 30 deg
    # of flap in free air, 12 / 14 deg at h/b 0.1; the classic one at about 17.7 deg)
    max_alpha_rad: float = 14.0 * DEG


@dataclass(frozen=True, slots=True)
class Approach:
    """Glide path and centerline tracking, airspeed on throttle."""

    speed_mps: float | None = None         # None: the trimmed airspeed of the start
    glide_path_rad: float = 3.0 * DEG
    aim_point_x_m: float = 150.0           # where the glide path meets the runway
    threshold_speed_mps: float = 33.0      # a faster approach slows to it on short final
    speed_reduction_start_m: float = 30.0  # main-wheel height where the slowing starts
    speed_reduction_end_m: float = 10.0    # ... and where the threshold speed is reached
    path_gain_per_s: float = 0.25          # climb-rate command per m of height error
    flight_path_gain: float = 1.0          # pitch per rad of flight-path error
    flight_path_integral_per_s: float = 1.0
    speed_gain_per_mps: float = 0.05       # throttle per m/s of speed error
    speed_integral_per_mps_s: float = 0.02
    throttle_per_rad: float = 1.0          # throttle per rad of flight-path command
    max_bank_rad: float = 25.0 * DEG
    lateral_frequency_radps: float = 0.35  # centerline loop natural frequency
    lateral_damping: float = 0.9
    max_lateral_accel_mps2: float = 2.5
    # gust additive (FAA-H-8083-3C, ch. 9, "Turbulent air approach and landing": add one
    # half of the gust factor): the pilot's estimate of the airspeed's standard deviation,
    # sigma_V, over gust_filter_s, times gust_additive (a Gaussian gust's peak is about
    # 2 sigma, half of it sigma), less gust_deadband_mps, at most gust_additive_max_mps,
    # added to the approach and threshold speeds and to the flare's float speed
    gust_additive: float = 1.0
    gust_additive_max_mps: float = 5.0
    gust_deadband_mps: float = 0.5
    gust_filter_s: float = 5.0


@dataclass(frozen=True, slots=True)
class Crosswind:
    """Crosswind technique: wing-low sideslip or crab with de-crab before touchdown."""

    technique: str = 'wing_low'
    max_sideslip_rad: float = 16.0 * DEG   # beyond it, crab for the rest (combination)
    wind_filter_s: float = 2.0             # time constant of the wind estimate
    heading_filter_s: float = 1.5          # time constant of the crab heading command
    decrab_height_m: float = 1.2           # main-wheel height of the de-crab
    decrab_time_constant_s: float = 0.7
    wingtip_margin_m: float = 0.5          # bank limit near the ground keeps this clearance


@dataclass(frozen=True, slots=True)
class Flare:
    """Exponential flare with an offset (docs/model.md section 14).

    Sink command ``-(h / tau) - touchdown_sink`` on the main-wheel height h; it starts at
    ``h = tau (sink - touchdown_sink)`` (within the bounds), so the command is continuous
    and the flare height scales with the sink rate. Power goes to idle over the flare in
    proportion to the height left, and over three time constants at the latest. Above
    ``float_speed_mps`` the airplane holds off at ``float_height_m`` while the speed bleeds
    (blended over ``float_speed_band_mps``). The pitch and flight-path loops lag the command
    by about 0.2 m/s of sink at contact, so the measured touchdown sink is about
    ``touchdown_sink_mps + 0.2``.
    """

    time_constant_s: float = 2.2
    touchdown_sink_mps: float = 0.15       # commanded sink at h = 0
    min_height_m: float = 2.0
    max_height_m: float = 8.0
    float_speed_mps: float = 33.0
    float_speed_band_mps: float = 3.0
    float_height_m: float = 0.3
    min_pitch_rad: float = 0.5 * DEG       # mains first
    max_pitch_rad: float = 11.0 * DEG      # below the tail-strike attitude
    throttle_rate_per_s: float = 0.3       # the fastest the throttle closes
    # a bounce (every wheel off the ground for bounce_time_s, the mains bounce_height_m up)
    # after the touchdown goes back to the flare: landing attitude held, not derotated in
    # the air (FAA-H-8083-3C, ch. 9, "Bouncing during touchdown"); negative time: never
    bounce_time_s: float = 0.25
    bounce_height_m: float = 0.3


@dataclass(frozen=True, slots=True)
class Rollout:
    """Touchdown, derotation and the ground roll to a stop.

    Centerline on the ground: lateral-speed command ``-(y + integral) / T``, yaw-rate
    command ``K (ydot_cmd - ydot) / V`` with ``K = 2.56 / T`` (a second-order loop with
    damping 0.8 for ``ydot ~ V psi``) and the heading held within ``max_heading``; the nose
    wheel, the rudder and the differential brakes act on the yaw-rate error.
    """

    bank_hold_s: float = 0.6                   # bank held after the first main touches
    bank_release_rate_radps: float = 3.0 * DEG  # then levelled at this rate
    derotation_rate_radps: float = 4.0 * DEG   # nose lowered at this rate ...
    derotation_pitch_rad: float = -1.0 * DEG   # ... to this pitch command
    elevator_rad: float = -12.0 * DEG          # elevator on the roll (negative: aft, keeps
    elevator_rate_radps: float = 5.0 * DEG     # the braking load off the nose strut)
    # pitch the rollout's pitch loop holds at most: below it the elevator stays at the aft
    # value, above it (the nose wheel lifting off; the Navion sits at 1.4 deg at rest) the
    # loop eases the elevator forward, to neutral at most, with pitch-rate damping
    nose_lift_pitch_rad: float = 0.0 * DEG
    centerline_time_constant_s: float = 3.0    # T of the lateral-speed command
    centerline_integral_s: float = 10.0
    max_lateral_speed_mps: float = 1.5
    heading_time_constant_s: float = 1.0       # yaw-rate error -> heading change
    max_heading_rad: float = 10.0 * DEG
    steering_rate_gain_s: float = 0.5          # steering per rad/s of yaw-rate error
    brake: float = 0.6                         # symmetric brake on the roll (0..1)
    brake_delay_s: float = 1.0                 # after nose-wheel contact
    brake_rate_per_s: float = 0.5
    brake_taper_speed_mps: float = 4.0         # brakes ease below it, to a quarter at rest
    differential_brake_per_rad: float = 3.0    # brake split per rad of heading change wanted
    stop_speed_mps: float = 0.1
    # flaps up this long after nose-wheel contact, to put the weight on the wheels
    # (FAA-H-8083-3C, ch. 9, crosswind after-landing roll); negative: leave them down
    flap_retract_delay_s: float = -1.0


@dataclass(frozen=True, slots=True)
class Takeoff:
    """Take-off roll, rotation, lift-off and climb-out; abort on command."""

    throttle: float = 1.0
    throttle_rate_per_s: float = 0.5
    roll_elevator_rad: float = 0.0
    rotate_speed_mps: float = 28.0
    rotation_pitch_rad: float = 9.0 * DEG
    rotation_rate_radps: float = 3.0 * DEG
    climb_speed_mps: float = 36.0
    max_climb_angle_rad: float = 8.0 * DEG
    max_pitch_rad: float = 12.0 * DEG
    climb_speed_gain_rad_per_mps: float = 1.0 * DEG
    climb_speed_integral_rad_per_mps_s: float = 0.2 * DEG
    climb_out_height_m: float = 3.0            # main-wheel height of lift-off -> climb-out
    abort_at_s: float | None = None            # abort at this time
    abort_at_speed_mps: float | None = None    # abort at this airspeed


@dataclass(frozen=True, slots=True)
class PilotConfig:
    """Everything the pilot law needs from a scenario."""

    mode: str = 'autoland'
    gains: Gains = field(default_factory=Gains)
    approach: Approach = field(default_factory=Approach)
    crosswind: Crosswind = field(default_factory=Crosswind)
    flare: Flare = field(default_factory=Flare)
    rollout: Rollout = field(default_factory=Rollout)
    takeoff: Takeoff = field(default_factory=Takeoff)


def _deg(sec: Section, key: str, default_rad: float, **bounds: float | bool) -> float:
    """A ``*_deg`` key read in degrees, returned in rad."""
    return sec.get_float(key, default_rad / DEG, **bounds) * DEG  # type: ignore[arg-type]


def _load_gains(sec: Section) -> Gains:
    d = Gains()
    g = Gains(
        pitch_per_rad=sec.get_float('pitch_per_rad', d.pitch_per_rad, positive=True),
        pitch_rate_s=sec.get_float('pitch_rate_s', d.pitch_rate_s, min_value=0.0),
        pitch_integral_per_s=sec.get_float('pitch_integral_per_s', d.pitch_integral_per_s,
                                           min_value=0.0),
        roll_per_rad=sec.get_float('roll_per_rad', d.roll_per_rad, positive=True),
        roll_rate_s=sec.get_float('roll_rate_s', d.roll_rate_s, min_value=0.0),
        roll_integral_per_s=sec.get_float('roll_integral_per_s', d.roll_integral_per_s,
                                          min_value=0.0),
        heading_per_rad=sec.get_float('heading_per_rad', d.heading_per_rad, positive=True),
        yaw_rate_s=sec.get_float('yaw_rate_s', d.yaw_rate_s, min_value=0.0),
        heading_integral_per_s=sec.get_float('heading_integral_per_s',
                                             d.heading_integral_per_s, min_value=0.0),
        reference_airspeed_mps=sec.get_float('reference_airspeed_mps',
                                             d.reference_airspeed_mps, positive=True),
        schedule_min=sec.get_float('schedule_min', d.schedule_min, positive=True),
        schedule_max=sec.get_float('schedule_max', d.schedule_max, positive=True),
        max_alpha_rad=_deg(sec, 'max_alpha_deg', d.max_alpha_rad, positive=True,
                           max_value=30.0),
    )
    if g.schedule_min > g.schedule_max:
        raise sec.error('schedule_max', 'must be >= schedule_min')
    sec.done()
    return g


def _load_approach(sec: Section) -> Approach:
    d = Approach()
    speed = sec.get_float('speed_mps', positive=True) if sec.has('speed_mps') else None
    a = Approach(
        speed_mps=speed,
        glide_path_rad=_deg(sec, 'glide_path_deg', d.glide_path_rad, positive=True,
                            max_value=10.0),
        aim_point_x_m=sec.get_float('aim_point_x_m', d.aim_point_x_m),
        threshold_speed_mps=sec.get_float('threshold_speed_mps', d.threshold_speed_mps,
                                          positive=True),
        speed_reduction_start_m=sec.get_float('speed_reduction_start_m',
                                              d.speed_reduction_start_m, positive=True),
        speed_reduction_end_m=sec.get_float('speed_reduction_end_m', d.speed_reduction_end_m,
                                            min_value=0.0),
        path_gain_per_s=sec.get_float('path_gain_per_s', d.path_gain_per_s, positive=True),
        flight_path_gain=sec.get_float('flight_path_gain', d.flight_path_gain,
                                       min_value=0.0),
        flight_path_integral_per_s=sec.get_float('flight_path_integral_per_s',
                                                 d.flight_path_integral_per_s,
                                                 min_value=0.0),
        speed_gain_per_mps=sec.get_float('speed_gain_per_mps', d.speed_gain_per_mps,
                                         positive=True),
        speed_integral_per_mps_s=sec.get_float('speed_integral_per_mps_s',
                                               d.speed_integral_per_mps_s, min_value=0.0),
        throttle_per_rad=sec.get_float('throttle_per_rad', d.throttle_per_rad,
                                       min_value=0.0),
        max_bank_rad=_deg(sec, 'max_bank_deg', d.max_bank_rad, positive=True,
                          max_value=60.0),
        lateral_frequency_radps=sec.get_float('lateral_frequency_radps',
                                              d.lateral_frequency_radps, positive=True),
        lateral_damping=sec.get_float('lateral_damping', d.lateral_damping, positive=True),
        max_lateral_accel_mps2=sec.get_float('max_lateral_accel_mps2',
                                             d.max_lateral_accel_mps2, positive=True),
        gust_additive=sec.get_float('gust_additive', d.gust_additive, min_value=0.0,
                                    max_value=3.0),
        gust_additive_max_mps=sec.get_float('gust_additive_max_mps', d.gust_additive_max_mps,
                                            min_value=0.0, max_value=15.0),
        gust_deadband_mps=sec.get_float('gust_deadband_mps', d.gust_deadband_mps,
                                        min_value=0.0),
        gust_filter_s=sec.get_float('gust_filter_s', d.gust_filter_s, positive=True),
    )
    if a.speed_reduction_end_m >= a.speed_reduction_start_m:
        raise sec.error('speed_reduction_end_m', 'must be below speed_reduction_start_m')
    sec.done()
    return a


def _load_crosswind(sec: Section) -> Crosswind:
    d = Crosswind()
    c = Crosswind(
        technique=sec.get_str('technique', d.technique, choices=TECHNIQUES),
        max_sideslip_rad=_deg(sec, 'max_sideslip_deg', d.max_sideslip_rad, min_value=0.0,
                              max_value=45.0),
        wind_filter_s=sec.get_float('wind_filter_s', d.wind_filter_s, positive=True),
        heading_filter_s=sec.get_float('heading_filter_s', d.heading_filter_s,
                                       positive=True),
        decrab_height_m=sec.get_float('decrab_height_m', d.decrab_height_m, min_value=0.0),
        decrab_time_constant_s=sec.get_float('decrab_time_constant_s',
                                             d.decrab_time_constant_s, positive=True),
        wingtip_margin_m=sec.get_float('wingtip_margin_m', d.wingtip_margin_m,
                                       min_value=0.0),
    )
    sec.done()
    return c


def _load_flare(sec: Section) -> Flare:
    d = Flare()
    f = Flare(
        time_constant_s=sec.get_float('time_constant_s', d.time_constant_s, positive=True),
        touchdown_sink_mps=sec.get_float('touchdown_sink_mps', d.touchdown_sink_mps,
                                         positive=True, max_value=3.0),
        min_height_m=sec.get_float('min_height_m', d.min_height_m, positive=True),
        max_height_m=sec.get_float('max_height_m', d.max_height_m, positive=True),
        float_speed_mps=sec.get_float('float_speed_mps', d.float_speed_mps, positive=True),
        float_speed_band_mps=sec.get_float('float_speed_band_mps', d.float_speed_band_mps,
                                           positive=True),
        float_height_m=sec.get_float('float_height_m', d.float_height_m, min_value=0.0),
        min_pitch_rad=_deg(sec, 'min_pitch_deg', d.min_pitch_rad, min_value=-10.0,
                           max_value=20.0),
        max_pitch_rad=_deg(sec, 'max_pitch_deg', d.max_pitch_rad, min_value=-10.0,
                           max_value=25.0),
        throttle_rate_per_s=sec.get_float('throttle_rate_per_s', d.throttle_rate_per_s,
                                          positive=True),
        bounce_time_s=sec.get_float('bounce_time_s', d.bounce_time_s, min_value=-1.0),
        bounce_height_m=sec.get_float('bounce_height_m', d.bounce_height_m, min_value=0.0),
    )
    if f.min_height_m > f.max_height_m:
        raise sec.error('max_height_m', 'must be >= min_height_m')
    if f.min_pitch_rad >= f.max_pitch_rad:
        raise sec.error('max_pitch_deg', 'must be greater than min_pitch_deg')
    sec.done()
    return f


def _load_rollout(sec: Section) -> Rollout:
    d = Rollout()
    r = Rollout(
        bank_hold_s=sec.get_float('bank_hold_s', d.bank_hold_s, min_value=0.0),
        bank_release_rate_radps=_deg(sec, 'bank_release_rate_deg_s',
                                     d.bank_release_rate_radps, positive=True),
        derotation_rate_radps=_deg(sec, 'derotation_rate_deg_s', d.derotation_rate_radps,
                                   positive=True),
        derotation_pitch_rad=_deg(sec, 'derotation_pitch_deg', d.derotation_pitch_rad,
                                  min_value=-10.0, max_value=10.0),
        elevator_rad=_deg(sec, 'elevator_deg', d.elevator_rad, min_value=-30.0,
                          max_value=30.0),
        elevator_rate_radps=_deg(sec, 'elevator_rate_deg_s', d.elevator_rate_radps,
                                 positive=True),
        nose_lift_pitch_rad=_deg(sec, 'nose_lift_pitch_deg', d.nose_lift_pitch_rad,
                                 min_value=-10.0, max_value=20.0),
        centerline_time_constant_s=sec.get_float('centerline_time_constant_s',
                                                 d.centerline_time_constant_s,
                                                 positive=True),
        centerline_integral_s=sec.get_float('centerline_integral_s',
                                            d.centerline_integral_s, positive=True),
        max_lateral_speed_mps=sec.get_float('max_lateral_speed_mps',
                                            d.max_lateral_speed_mps, positive=True),
        heading_time_constant_s=sec.get_float('heading_time_constant_s',
                                              d.heading_time_constant_s, positive=True),
        max_heading_rad=_deg(sec, 'max_heading_deg', d.max_heading_rad, positive=True,
                             max_value=45.0),
        steering_rate_gain_s=sec.get_float('steering_rate_gain_s', d.steering_rate_gain_s,
                                           min_value=0.0),
        brake=sec.get_float('brake', d.brake, min_value=0.0, max_value=1.0),
        brake_delay_s=sec.get_float('brake_delay_s', d.brake_delay_s, min_value=0.0),
        brake_rate_per_s=sec.get_float('brake_rate_per_s', d.brake_rate_per_s,
                                       positive=True),
        brake_taper_speed_mps=sec.get_float('brake_taper_speed_mps', d.brake_taper_speed_mps,
                                            positive=True),
        differential_brake_per_rad=sec.get_float('differential_brake_per_rad',
                                                 d.differential_brake_per_rad,
                                                 min_value=0.0),
        stop_speed_mps=sec.get_float('stop_speed_mps', d.stop_speed_mps, positive=True),
        flap_retract_delay_s=sec.get_float('flap_retract_delay_s', d.flap_retract_delay_s,
                                           min_value=-1.0),
    )
    sec.done()
    return r


def _load_takeoff(sec: Section) -> Takeoff:
    d = Takeoff()
    abort_t = sec.get_float('abort_at_s', min_value=0.0) if sec.has('abort_at_s') else None
    abort_v = (sec.get_float('abort_at_speed_mps', positive=True)
               if sec.has('abort_at_speed_mps') else None)
    k = Takeoff(
        throttle=sec.get_float('throttle', d.throttle, positive=True, max_value=1.0),
        throttle_rate_per_s=sec.get_float('throttle_rate_per_s', d.throttle_rate_per_s,
                                          positive=True),
        roll_elevator_rad=_deg(sec, 'roll_elevator_deg', d.roll_elevator_rad,
                               min_value=-30.0, max_value=30.0),
        rotate_speed_mps=sec.get_float('rotate_speed_mps', d.rotate_speed_mps,
                                       positive=True),
        rotation_pitch_rad=_deg(sec, 'rotation_pitch_deg', d.rotation_pitch_rad,
                                positive=True, max_value=25.0),
        rotation_rate_radps=_deg(sec, 'rotation_rate_deg_s', d.rotation_rate_radps,
                                 positive=True),
        climb_speed_mps=sec.get_float('climb_speed_mps', d.climb_speed_mps, positive=True),
        max_climb_angle_rad=_deg(sec, 'max_climb_angle_deg', d.max_climb_angle_rad,
                                 positive=True, max_value=30.0),
        max_pitch_rad=_deg(sec, 'max_pitch_deg', d.max_pitch_rad, positive=True,
                           max_value=30.0),
        climb_speed_gain_rad_per_mps=_deg(sec, 'climb_speed_gain_deg_per_mps',
                                          d.climb_speed_gain_rad_per_mps, min_value=0.0),
        climb_speed_integral_rad_per_mps_s=_deg(sec, 'climb_speed_integral_deg_per_mps_s',
                                                d.climb_speed_integral_rad_per_mps_s,
                                                min_value=0.0),
        climb_out_height_m=sec.get_float('climb_out_height_m', d.climb_out_height_m,
                                         min_value=0.0),
        abort_at_s=abort_t,
        abort_at_speed_mps=abort_v,
    )
    if k.rotation_pitch_rad > k.max_pitch_rad:
        raise sec.error('rotation_pitch_deg', 'must not exceed max_pitch_deg')
    sec.done()
    return k


def load_pilot(section: Section, mode: str) -> PilotConfig:
    """Read and validate the ``controls.pilot`` mapping of a scenario.

    Args:
        section: the mapping (may be empty: every key has a Navion default).
        mode: 'autoland' or 'takeoff' (the scenario's ``controls.mode``).

    Raises:
        ConfigError: naming the file and the key, for unknown keys, unknown technique
            names, negative speeds, NaN and other values out of range.
    """
    if mode not in MODES:
        raise section.error('', f'unknown pilot mode {mode!r}; expected one of '
                            f'{", ".join(MODES)}')
    cfg = PilotConfig(
        mode=mode,
        gains=_load_gains(section.get_section('gains', {})),
        approach=_load_approach(section.get_section('approach', {})),
        crosswind=_load_crosswind(section.get_section('crosswind', {})),
        flare=_load_flare(section.get_section('flare', {})),
        rollout=_load_rollout(section.get_section('rollout', {})),
        takeoff=_load_takeoff(section.get_section('takeoff', {})),
    )
    section.done()
    return cfg


def _rel_cg(point: tuple[float, float, float], cg: tuple[float, float, float]
            ) -> tuple[float, float, float]:
    return (point[0] - cg[0], point[1] - cg[1], point[2] - cg[2])


def _with_sideslip(x: Arr, beta: float) -> Arr:
    """The state with the body velocity turned to a sideslip (same speed, same alpha)."""
    out = x.copy()
    speed = float(np.linalg.norm(x[3:6]))
    uw = math.hypot(x[3], x[5])
    out[3] = x[3] / uw * speed * math.cos(beta)
    out[5] = x[5] / uw * speed * math.cos(beta)
    out[4] = speed * math.sin(beta)
    return out


def sideslip_ratios(sim: Simulation, x_ref: Arr, act_ref: Arr
                    ) -> tuple[float, float, float]:
    """Steady-sideslip feed-forwards from the compiled model's own derivatives.

    Solves ``L_beta + L_da ka + L_dr kr = 0``, ``N_beta + N_da ka + N_dr kr = 0`` for the
    aileron ``ka`` and rudder ``kr`` per rad of sideslip (the steady-sideslip trim of
    docs/model.md section 14, linearised in the moments), and returns with them the
    lateral load factor of that sideslip per rad and per Pa of dynamic pressure,
    ``(Y_beta + Y_da ka + Y_dr kr) / (m g q)``. Derivatives by central differences at
    ``x_ref``.
    """
    env = np.zeros(L.N_ENV)
    xdot = np.zeros_like(x_ref)
    y = np.zeros_like(sim.y)

    def forces(x: Arr, act: Arr) -> tuple[float, float, float]:
        derivatives(x, act, env, sim.p, sim.aero_arrays, xdot, y, True)
        return (float(y[L.Y_MOMENT_AERO_BODY_NM]), float(y[L.Y_MOMENT_AERO_BODY_NM + 2]),
                float(y[L.Y_FORCE_AERO_BODY_N + 1]))

    derivatives(x_ref, act_ref, env, sim.p, sim.aero_arrays, xdot, y, True)
    qbar = float(y[L.Y_QBAR_PA])
    h = 0.02
    lp, n_p, yp = forces(_with_sideslip(x_ref, h), act_ref)
    lm, nm, ym = forces(_with_sideslip(x_ref, -h), act_ref)
    cols = []
    for k in (L.A_AILERON_RAD, L.A_RUDDER_RAD):
        ap = act_ref.copy()
        am = act_ref.copy()
        ap[k] += h
        am[k] -= h
        l1, n1, y1 = forces(x_ref, ap)
        l2, n2, y2 = forces(x_ref, am)
        cols.append(((l1 - l2) / (2 * h), (n1 - n2) / (2 * h), (y1 - y2) / (2 * h)))
    mat = np.array([[cols[0][0], cols[1][0]], [cols[0][1], cols[1][1]]])
    rhs = -np.array([(lp - lm) / (2 * h), (n_p - nm) / (2 * h)])
    if abs(np.linalg.det(mat)) < 1e-12 * max(1.0, float(np.max(np.abs(mat))) ** 2):
        return 0.0, 0.0, 0.0
    ka, kr = (float(v) for v in np.linalg.solve(mat, rhs))
    side = (yp - ym) / (2 * h) + cols[0][2] * ka + cols[1][2] * kr
    weight = float(sim.p[L.P_MASS_KG] * sim.p[L.P_GRAVITY_MPS2])
    kny = side / (weight * qbar) if qbar > 1.0 else 0.0
    return ka, kr, kny


def _reference_state(sim: Simulation, speed_mps: float) -> Arr:
    """Straight, level-ish flight well above the ground at a speed (no trim needed)."""
    x = np.zeros_like(sim.x)
    alpha = 0.08
    x[2] = -100.0
    x[3] = speed_mps * math.cos(alpha)
    x[5] = speed_mps * math.sin(alpha)
    x[7] = alpha
    return x


def pack_pilot(cfg: PilotConfig, scn: Scenario, sim: Simulation, tr: TrimResult | None
               ) -> Arr:
    """The packed parameter array of the compiled law (layout in ``pilot.layout``).

    Raises:
        ConfigError: when the scenario cannot be flown in this mode (an autoland needs a
            flight start, a take-off a start at rest), or the airplane lacks main gear.
    """
    from terminal_sim_ros.scenario import FlightStart
    src = scn.source
    flying = isinstance(scn.start, FlightStart)
    if cfg.mode == 'autoland' and not flying:
        raise ConfigError(src, 'controls.mode', 'autoland needs initial.condition: flight')
    if cfg.mode == 'takeoff' and flying:
        raise ConfigError(src, 'controls.mode', 'takeoff needs initial.condition: at_rest')
    ac = scn.aircraft
    cg = scn.options.cg_offset_m
    legs = ac.legs
    steer = [i for i, leg in enumerate(legs) if leg.steerable]
    if steer:
        nose = steer[0]
    elif legs:
        nose = int(np.argmax([leg.contact_point_m[0] for leg in legs]))
    else:
        nose = -1
    mains = [i for i in range(len(legs)) if i != nose]
    if not mains:
        raise ConfigError(ac.source, 'gear', 'the pilot needs main gear legs')
    left = min(mains, key=lambda i: legs[i].contact_point_m[1])
    right = max(mains, key=lambda i: legs[i].contact_point_m[1])
    pp = np.zeros(P.N_PP)
    pp[P.PP_KIND] = P.KIND_AUTOLAND if cfg.mode == 'autoland' else P.KIND_TAKEOFF
    pp[P.PP_TECHNIQUE] = (P.TECHNIQUE_WING_LOW if cfg.crosswind.technique == 'wing_low'
                          else P.TECHNIQUE_CRAB)
    pp[P.PP_G_MPS2] = scn.options.gravity_mps2
    pp[P.PP_NOSE_LEG] = nose
    pp[P.PP_LEFT_LEG] = left
    pp[P.PP_RIGHT_LEG] = right
    pl = _rel_cg(legs[left].contact_point_m, cg)
    pr = _rel_cg(legs[right].contact_point_m, cg)
    pp[P.PP_LEFT_M:P.PP_LEFT_M + 3] = pl
    pp[P.PP_RIGHT_M:P.PP_RIGHT_M + 3] = pr
    if nose >= 0:
        pp[P.PP_WHEELBASE_M] = max(legs[nose].contact_point_m[0] - 0.5 * (pl[0] + pr[0])
                                   - cg[0], 0.5)
    else:
        pp[P.PP_WHEELBASE_M] = 2.0
    points = ac.points
    half_span = 0.5 * ac.wing_span_m
    if points:
        lt = min(points, key=lambda pt: pt.point_m[1])
        rt = max(points, key=lambda pt: pt.point_m[1])
        if lt.point_m[1] < -0.25 * half_span and rt.point_m[1] > 0.25 * half_span:
            pp[P.PP_TIP_LEFT_M:P.PP_TIP_LEFT_M + 3] = _rel_cg(lt.point_m, cg)
            pp[P.PP_TIP_RIGHT_M:P.PP_TIP_RIGHT_M + 3] = _rel_cg(rt.point_m, cg)
            pp[P.PP_HAS_TIPS] = 1.0
    act = ac.actuators
    pp[P.PP_ELEV_MIN] = act['elevator'].min_value
    pp[P.PP_ELEV_MAX] = act['elevator'].max_value
    pp[P.PP_AIL_MAX] = min(-act['aileron'].min_value, act['aileron'].max_value)
    pp[P.PP_RUD_MAX] = min(-act['rudder'].min_value, act['rudder'].max_value)
    pp[P.PP_STEER_MAX] = min(-act['nose_wheel_steering'].min_value,
                             act['nose_wheel_steering'].max_value)

    g = cfg.gains
    if tr is not None:
        ka, kr, kny = sideslip_ratios(sim, tr.x, tr.act)
    else:
        ka, kr, kny = sideslip_ratios(sim, _reference_state(sim, g.reference_airspeed_mps),
                                      sim.act.copy())
    pp[P.PP_KA_BETA] = ka
    pp[P.PP_KR_BETA] = kr
    pp[P.PP_KNY_BETA] = kny
    pp[P.PP_Q_REF_PA] = 0.5 * RHO0_KGPM3 * g.reference_airspeed_mps ** 2
    pp[P.PP_SCHED_MIN] = g.schedule_min
    pp[P.PP_SCHED_MAX] = g.schedule_max
    pp[P.PP_ALPHA_MAX] = g.max_alpha_rad
    pp[P.PP_K_PITCH] = g.pitch_per_rad
    pp[P.PP_K_PITCH_RATE] = g.pitch_rate_s
    pp[P.PP_KI_PITCH] = g.pitch_integral_per_s
    pp[P.PP_K_ROLL] = g.roll_per_rad
    pp[P.PP_K_ROLL_RATE] = g.roll_rate_s
    pp[P.PP_KI_ROLL] = g.roll_integral_per_s
    pp[P.PP_K_HEADING] = g.heading_per_rad
    pp[P.PP_K_YAW_RATE] = g.yaw_rate_s
    pp[P.PP_KI_HEADING] = g.heading_integral_per_s

    a = cfg.approach
    if a.speed_mps is not None:
        v_app = a.speed_mps
    elif tr is not None:
        v_app = tr.airspeed_mps
    else:
        v_app = cfg.flare.float_speed_mps
    pp[P.PP_V_APP] = v_app
    pp[P.PP_TAN_GS] = math.tan(a.glide_path_rad)
    pp[P.PP_X_AIM_M] = a.aim_point_x_m
    pp[P.PP_V_THRESHOLD] = a.threshold_speed_mps
    pp[P.PP_H_SPEED_HIGH] = a.speed_reduction_start_m
    pp[P.PP_H_SPEED_LOW] = a.speed_reduction_end_m
    pp[P.PP_K_PATH] = a.path_gain_per_s
    pp[P.PP_K_GAMMA] = a.flight_path_gain
    pp[P.PP_KI_GAMMA] = a.flight_path_integral_per_s
    pp[P.PP_K_SPEED] = a.speed_gain_per_mps
    pp[P.PP_KI_SPEED] = a.speed_integral_per_mps_s
    pp[P.PP_K_THR_GAMMA] = a.throttle_per_rad
    pp[P.PP_PHI_MAX] = a.max_bank_rad
    pp[P.PP_K_Y] = a.lateral_frequency_radps ** 2
    pp[P.PP_K_YDOT] = 2.0 * a.lateral_damping * a.lateral_frequency_radps
    pp[P.PP_A_LAT_MAX] = a.max_lateral_accel_mps2
    pp[P.PP_GUST_K] = a.gust_additive
    pp[P.PP_GUST_MAX] = a.gust_additive_max_mps
    pp[P.PP_GUST_DEADBAND] = a.gust_deadband_mps
    pp[P.PP_TAU_GUST] = a.gust_filter_s

    c = cfg.crosswind
    pp[P.PP_BETA_MAX] = c.max_sideslip_rad
    pp[P.PP_TAU_WIND] = c.wind_filter_s
    pp[P.PP_H_DECRAB] = c.decrab_height_m
    pp[P.PP_TAU_DECRAB] = c.decrab_time_constant_s
    pp[P.PP_TIP_MARGIN_M] = c.wingtip_margin_m
    pp[P.PP_TAU_HEADING] = c.heading_filter_s

    f = cfg.flare
    pp[P.PP_TAU_FLARE] = f.time_constant_s
    pp[P.PP_SINK_TD] = f.touchdown_sink_mps
    pp[P.PP_H_FLARE_MIN] = f.min_height_m
    pp[P.PP_H_FLARE_MAX] = f.max_height_m
    pp[P.PP_V_FLOAT] = f.float_speed_mps
    pp[P.PP_DV_FLOAT] = f.float_speed_band_mps
    pp[P.PP_H_FLOAT] = f.float_height_m
    pp[P.PP_THETA_FLARE_MIN] = f.min_pitch_rad
    pp[P.PP_THETA_FLARE_MAX] = f.max_pitch_rad
    pp[P.PP_THR_RATE_FLARE] = f.throttle_rate_per_s
    pp[P.PP_T_BOUNCE] = f.bounce_time_s
    pp[P.PP_H_BOUNCE] = f.bounce_height_m

    r = cfg.rollout
    pp[P.PP_PHI_RELEASE_RATE] = r.bank_release_rate_radps
    pp[P.PP_T_BANK_HOLD] = r.bank_hold_s
    pp[P.PP_DEROT_RATE] = r.derotation_rate_radps
    pp[P.PP_THETA_GROUND] = r.derotation_pitch_rad
    pp[P.PP_ELEV_ROLLOUT] = r.elevator_rad
    pp[P.PP_ELEV_RATE] = r.elevator_rate_radps
    pp[P.PP_THETA_NOSE_LIFT] = r.nose_lift_pitch_rad
    pp[P.PP_T_CENTERLINE] = r.centerline_time_constant_s
    pp[P.PP_T_CENTERLINE_I] = r.centerline_integral_s
    pp[P.PP_YDOT_MAX] = r.max_lateral_speed_mps
    pp[P.PP_T_HEADING_G] = r.heading_time_constant_s
    pp[P.PP_PSI_G_MAX] = r.max_heading_rad
    pp[P.PP_K_STEER_RATE] = r.steering_rate_gain_s
    pp[P.PP_BRAKE_MAX] = r.brake
    pp[P.PP_BRAKE_DELAY] = r.brake_delay_s
    pp[P.PP_BRAKE_RATE] = r.brake_rate_per_s
    pp[P.PP_V_BRAKE_TAPER] = r.brake_taper_speed_mps
    pp[P.PP_K_DIFF_BRAKE] = r.differential_brake_per_rad
    pp[P.PP_V_STOP] = r.stop_speed_mps
    pp[P.PP_FLAP_RETRACT_DELAY] = r.flap_retract_delay_s

    k = cfg.takeoff
    pp[P.PP_THR_TO] = k.throttle
    pp[P.PP_THR_RATE_TO] = k.throttle_rate_per_s
    pp[P.PP_ELEV_TO_ROLL] = k.roll_elevator_rad
    pp[P.PP_V_ROTATE] = k.rotate_speed_mps
    pp[P.PP_THETA_ROT] = k.rotation_pitch_rad
    pp[P.PP_ROT_RATE] = k.rotation_rate_radps
    pp[P.PP_V_CLIMB] = k.climb_speed_mps
    pp[P.PP_GAMMA_CLIMB_MAX] = k.max_climb_angle_rad
    pp[P.PP_K_CLIMB_SPEED] = k.climb_speed_gain_rad_per_mps
    pp[P.PP_KI_CLIMB_SPEED] = k.climb_speed_integral_rad_per_mps_s
    pp[P.PP_H_CLIMB] = k.climb_out_height_m
    pp[P.PP_ABORT_T] = k.abort_at_s if k.abort_at_s is not None else -1.0
    pp[P.PP_ABORT_V] = k.abort_at_speed_mps if k.abort_at_speed_mps is not None else -1.0
    pp[P.PP_THETA_CLIMB_MAX] = k.max_pitch_rad
    if not np.all(np.isfinite(pp)):
        raise ConfigError(src, 'controls.pilot', 'the packed pilot parameters are not finite')
    return pp


def init_pilot_state(cfg: PilotConfig, pparams: Arr) -> Arr:
    """The pilot state at the start: the first mode; filters set on the first step."""
    ps = np.zeros(P.N_PS)
    ps[P.PS_MODE] = P.MODE_APPROACH if cfg.mode == 'autoland' else P.MODE_TAKEOFF_ROLL
    ps[P.PS_INIT] = 0.0
    del pparams
    return ps

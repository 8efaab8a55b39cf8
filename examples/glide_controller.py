"""A landing controller written in plain Python against the controller protocol.

:class:`GlideAndFlare` flies a straight-in approach on a glide path, flares, lands and
brakes to a stop, reading only the observation (``obs``: the state by name) and answering
commands by name. The same class flies offline and as a ROS 2 node, unchanged:

Offline (no ROS)::

    import terminal_sim_ros as ts
    from glide_controller import GlideAndFlare
    run = ts.simulate('calm_no_flare', controller=GlideAndFlare())
    print(run.summary.touchdown)

or ``terminal-sim sim calm_no_flare --controller examples/glide_controller.py:GlideAndFlare``.

In the node graph, lockstep (the controller node answers every published state)::

    terminal-sim launch calm_no_flare --lockstep \\
        --controller examples/glide_controller.py:GlideAndFlare

Both give the same landing, every figure to 1e-9 (``test/ros/test_controller_graph.py``).

The law: the elevator holds a pitch attitude (PI on the pitch error, with rate damping,
around the trimmed elevator); the pitch command is a PI law on the flight-path error. In the
approach the flight path closes on a 3 deg glide path and the throttle holds an approach
speed below the trim speed. Below the flare height (of the main wheels) the sink rate
commanded shrinks with the wheel height, from the sink at the flare's start to a touchdown
sink, with a pitch feed-forward rising as the height falls, and the throttle closes toward a
small remainder; near the runway the attitude is held. As the mains touch, the pitch command
steps down a little, is held briefly, then lowered until the nose wheel is down; then the
elevator goes aft (eased if the nose lifts), the flaps come up, and the brakes come on
gradually. The ailerons hold the wings level toward the centerline, the rudder damps yaw,
and on the ground the nose wheel steers to the centerline. Gains suit the shipped Navion.
"""

from __future__ import annotations

import math
from typing import Any

DEG = math.pi / 180.0
APPROACH_SPEED_MPS = 30.0     # airspeed on the glide path (the scenario trims at 32 m/s)
GLIDE_PATH_RAD = 3.0 * DEG    # approach flight path below the horizon
AIM_POINT_X_M = 80.0          # where the glide path (of the CG) meets the runway
PATH_GAIN_RAD_PER_M = 0.02    # flight-path correction per m of height off the glide path
PATH_CORRECTION_MAX_RAD = 0.05
APPROACH_PITCH_LIMIT_RAD = 10.0 * DEG
GAMMA_P = 2.0                 # pitch per rad of flight-path error
GAMMA_I_PER_S = 2.0           # pitch per rad of flight-path error per s
PITCH_P = 3.0                 # elevator per rad of pitch error
PITCH_I_PER_S = 2.0           # elevator per rad of pitch error per s
PITCH_RATE_S = 0.8            # elevator per rad/s of pitch rate
ELEVATOR_INTEGRAL_MAX_RAD = 0.05  # anti-windup: the elevator the pitch integral moves at most
SPEED_P_PER_MPS = 0.15        # throttle per m/s of airspeed error
SPEED_I_PER_MPS_S = 0.03      # throttle per m/s of airspeed error per s
SPEED_INTEGRAL_MAX_M = 20.0   # anti-windup of the airspeed integral (m/s times s)
MAIN_WHEELS_BELOW_CG_M = 1.37  # CG height with the main wheels touching, struts extended
FLARE_HEIGHT_M = 5.0          # main-wheel height at which the flare begins
FLARE_END_HEIGHT_M = 0.3      # ... the touchdown sink is reached; the attitude then held
TOUCHDOWN_SINK_MPS = 0.15     # sink rate aimed at as the wheels meet the runway
FLARE_POWER_LEFT = 0.2        # fraction of the flare's initial throttle left at touchdown
FLARE_PITCH_RISE_RAD = 4.0 * DEG  # pitch added over the flare (feed-forward, with the height)
FLARE_PITCH_MIN_RAD = 2.0 * DEG   # mains first
FLARE_PITCH_MAX_RAD = 9.0 * DEG   # well below the 13 deg tail-strike attitude
TOUCHDOWN_PITCH_DROP_RAD = 2.0 * DEG  # pitch command step down as the mains touch (no skip)
TOUCHDOWN_HOLD_S = 0.3        # that attitude held this long, then ...
DEROTATION_RATE_RADPS = 3.0 * DEG  # ... the pitch command lowered at this rate
ROLLOUT_ELEVATOR_RAD = -12.0 * DEG  # aft elevator on the roll, off the nose strut ...
NOSE_LIFT_PITCH_RAD = 0.0 * DEG   # ... eased above this pitch (the nose wheel lifting)
NOSE_LIFT_GAIN = 10.0         # elevator per rad of pitch above it
BRAKE = 0.6                   # brake setting on the rollout
BRAKE_RATE_PER_S = 1.0        # brakes come on at this rate after nose-wheel contact
STOP_SPEED_MPS = 0.1          # ground speed counted as stopped
CENTERLINE_BANK_PER_M = 0.01  # bank command per m off the centerline (rad/m)
HEADING_BANK = 0.5            # bank command per rad of heading
BANK_LIMIT_RAD = 0.1
ROLL_P, ROLL_RATE_S, AILERON_LIMIT_RAD = 0.5, 0.1, 0.3   # aileron per rad, per rad/s
YAW_DAMPER_S = 0.3            # rudder per rad/s of yaw rate
STEER_PER_M, STEER_HEADING, STEER_LIMIT_RAD = 0.05, 0.5, 0.3  # nose wheel per m, per rad


class GlideAndFlare:
    """Approach on a glide path, flare, touchdown and rollout to a stop."""

    def __init__(self) -> None:
        self.mode = 'approach'
        self._trim: dict[str, float] | None = None
        self._speed_integral = 0.0
        self._pitch_integral_rad = 0.0       # the flight-path loop's integral (a pitch)
        self._elevator_integral_rad = 0.0    # the pitch loop's integral (an elevator)
        self._pitch_cmd_rad = 0.0
        self._flare_sink_mps = 0.0
        self._flare_throttle = 0.0
        self._throttle = 0.0
        self._touchdown_time_s = 0.0
        self._brake = 0.0

    def command(self, obs: Any) -> dict[str, float]:
        """Commands by name for the period starting at ``obs.time_s``."""
        if self._trim is None:                       # the trimmed start: hold its settings
            self._trim = obs.surfaces
            self._pitch_integral_rad = obs.theta_rad
        trim, dt, t = self._trim, obs.period_s, obs.time_s
        h_wheels = obs.height_cg_m - MAIN_WHEELS_BELOW_CG_M
        legs = obs.legs
        mains_down = any(leg.contact for name, leg in legs.items() if name != 'nose')
        nose_down = 'nose' in legs and legs['nose'].contact
        if self.mode == 'approach' and h_wheels < FLARE_HEIGHT_M:
            self.mode, self._flare_throttle = 'flare', self._throttle
        if self.mode == 'flare' and mains_down:
            self.mode, self._touchdown_time_s = 'derotation', t
            self._pitch_cmd_rad = obs.theta_rad - TOUCHDOWN_PITCH_DROP_RAD
        if self.mode == 'derotation' and nose_down:
            self.mode = 'rollout'
        if self.mode == 'rollout' and math.hypot(obs.u_body_mps, obs.v_body_mps) < STOP_SPEED_MPS:
            self.mode = 'stopped'

        # flight path over the runway from the body velocities and attitude (z down)
        sphi, cphi = math.sin(obs.phi_rad), math.cos(obs.phi_rad)
        sth, cth = math.sin(obs.theta_rad), math.cos(obs.theta_rad)
        vz = -obs.u_body_mps * sth + (obs.v_body_mps * sphi + obs.w_body_mps * cphi) * cth
        speed = math.hypot(obs.u_body_mps, obs.w_body_mps)
        gamma = math.atan2(-vz, speed)

        out: dict[str, float] = {}
        throttle = 0.0
        if self.mode == 'approach':
            # the glide path's height at this x, and a flight path that closes on it
            h_path = (AIM_POINT_X_M - obs.x_rwy_m) * math.tan(GLIDE_PATH_RAD)
            gamma_cmd = -GLIDE_PATH_RAD + _clip(PATH_GAIN_RAD_PER_M * (h_path - obs.height_cg_m),
                                                -PATH_CORRECTION_MAX_RAD, PATH_CORRECTION_MAX_RAD)
            self._flight_path_loop(gamma_cmd - gamma, 0.0, -APPROACH_PITCH_LIMIT_RAD,
                                   APPROACH_PITCH_LIMIT_RAD, dt)
            self._flare_sink_mps = vz
            speed_error = APPROACH_SPEED_MPS - obs.airspeed_mps
            self._speed_integral = _clip(self._speed_integral + dt * speed_error,
                                         -SPEED_INTEGRAL_MAX_M, SPEED_INTEGRAL_MAX_M)
            throttle = (trim['throttle'] + SPEED_P_PER_MPS * speed_error
                        + SPEED_I_PER_MPS_S * self._speed_integral)
        elif self.mode == 'flare':
            # a sink rate that shrinks with the wheel height, the power coming off with it
            frac = _clip((h_wheels - FLARE_END_HEIGHT_M) / (FLARE_HEIGHT_M - FLARE_END_HEIGHT_M),
                         0.0, 1.0)
            sink_cmd = TOUCHDOWN_SINK_MPS + (self._flare_sink_mps - TOUCHDOWN_SINK_MPS) * frac
            if frac > 0.0:
                gamma_cmd = -math.asin(_clip(sink_cmd / max(speed, 1.0), -1.0, 1.0))
                self._flight_path_loop(gamma_cmd - gamma, FLARE_PITCH_RISE_RAD * (1.0 - frac),
                                       FLARE_PITCH_MIN_RAD, FLARE_PITCH_MAX_RAD, dt)
            throttle = self._flare_throttle * (FLARE_POWER_LEFT + (1.0 - FLARE_POWER_LEFT)
                                               * _clip(h_wheels / FLARE_HEIGHT_M, 0.0, 1.0))
        elif self.mode == 'derotation' and t > self._touchdown_time_s + TOUCHDOWN_HOLD_S:
            self._pitch_cmd_rad -= dt * DEROTATION_RATE_RADPS
        if self.mode in ('rollout', 'stopped'):
            # aft elevator, eased as the nose wheel lifts; flaps up; brakes in gradually
            out['elevator'] = _clip(NOSE_LIFT_GAIN * (obs.theta_rad - NOSE_LIFT_PITCH_RAD),
                                    ROLLOUT_ELEVATOR_RAD, 0.0)
            out['flap'] = 0.0
            self._brake = min(self._brake + dt * BRAKE_RATE_PER_S, BRAKE)
            out['brake_left'] = out['brake_right'] = self._brake
        else:
            pitch_error = obs.theta_rad - self._pitch_cmd_rad
            self._elevator_integral_rad = _clip(
                self._elevator_integral_rad + dt * PITCH_I_PER_S * pitch_error,
                -ELEVATOR_INTEGRAL_MAX_RAD, ELEVATOR_INTEGRAL_MAX_RAD)
            out['elevator'] = (trim['elevator'] + self._elevator_integral_rad
                               + PITCH_P * pitch_error + PITCH_RATE_S * obs.q_body_radps)
        if mains_down or self.mode != 'flare' and self.mode != 'approach':
            out['nose_wheel_steering'] = _clip(-STEER_PER_M * obs.y_rwy_m
                                               - STEER_HEADING * obs.psi_rad,
                                               -STEER_LIMIT_RAD, STEER_LIMIT_RAD)
        out['throttle'] = self._throttle = _clip(throttle, 0.0, 1.0)
        # wings level toward the centerline, yaw damper
        phi_cmd = _clip(-CENTERLINE_BANK_PER_M * obs.y_rwy_m - HEADING_BANK * obs.psi_rad,
                        -BANK_LIMIT_RAD, BANK_LIMIT_RAD)
        out['aileron'] = _clip(ROLL_P * (obs.phi_rad - phi_cmd) + ROLL_RATE_S * obs.p_body_radps,
                               -AILERON_LIMIT_RAD, AILERON_LIMIT_RAD)
        out['rudder'] = YAW_DAMPER_S * obs.r_body_radps
        return out

    def _flight_path_loop(self, error: float, pitch_ff: float, lo: float, hi: float,
                          dt: float) -> None:
        """Pitch command from the flight-path error (PI, limited) plus a feed-forward."""
        self._pitch_integral_rad = _clip(self._pitch_integral_rad + dt * GAMMA_I_PER_S * error,
                                         lo, hi)
        self._pitch_cmd_rad = _clip(self._pitch_integral_rad + GAMMA_P * error + pitch_ff,
                                    lo, hi)


def _clip(v: float, lo: float, hi: float) -> float:
    return min(max(v, lo), hi)

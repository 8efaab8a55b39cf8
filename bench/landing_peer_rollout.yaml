# The sweep benchmark's landing with the rollout flown the way bench/jsbsim_peer.py flies
# the L17's: brakes 0.6 applied at once 1 s after nose-wheel contact and held to the stop
# (no ramp, no easing near the stop), the run ending 1 s after the stop. Everything else is
# config/scenarios/crosswind_8mps.yaml (the sweep sets speed, crosswind and technique).
schema_version: 1
name: landing_peer_rollout
description: crosswind_8mps with the peer benchmark's rollout braking and 1 s stop hold
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
model: {ground_effect: true}
initial:
  condition: flight
  height_m: 30.0
  airspeed_mps: 33.0
  gamma_deg: -3.0
  flap_deg: 30.0
  x_m: -396.0
  technique: wing_low
wind:
  steady: {speed_mps: 8.0, from_relative_deg: -90.0}
  shear: {model: none}
controls:
  mode: autoland
  pilot:
    crosswind: {technique: wing_low}
    approach: {glide_path_deg: 3.0, aim_point_x_m: 150.0}
    rollout: {brake: 0.6, brake_delay_s: 1.0, brake_rate_per_s: 50.0,
              brake_taper_speed_mps: 0.01}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 90.0, stop_hold_s: 1.0}

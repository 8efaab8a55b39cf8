# The reference work's crosswind case: 8 m/s steady wind from the left, perpendicular to
# the runway. Landing flaps, trimmed on the 3 deg glide path with the nose on the runway
# heading (wing-low sideslip, left wing down), flown by the autoland: flare, touchdown on
# the upwind (left) main first, derotation, rollout with nose-wheel steering and brakes to
# a stop.
schema_version: 1
name: crosswind_8mps
description: 8 m/s crosswind from the left, wing-low approach, flare, rollout to a stop
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
model: {ground_effect: true}
initial:
  condition: flight
  height_m: 30.0          # CG above the runway
  airspeed_mps: 33.0      # about 1.3 Vso with 30 deg flaps
  gamma_deg: -3.0
  flap_deg: 30.0
  x_m: -396.0             # on the 3 deg glide path to the aim point at x = 150 m
  technique: wing_low     # trimmed with the nose on the runway heading
wind:
  steady: {speed_mps: 8.0, from_relative_deg: -90.0}
  shear: {model: none}
controls:
  mode: autoland
  pilot:
    crosswind: {technique: wing_low}
    approach: {glide_path_deg: 3.0, aim_point_x_m: 150.0}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 90.0, stop_hold_s: 2.0}

# 8 m/s steady crosswind from the left, flown in a crab: trimmed on the 3 deg glide path
# with zero sideslip and the nose into the wind, the autoland holds the crab through the
# flare and de-crabs with the rudder about a second before touchdown (main wheels 1.2 m
# above the runway) while the bank law keeps the track, then the wing-low upwind wheel
# touches first and the rollout with nose-wheel steering and brakes ends at a stop.
schema_version: 1
name: crosswind_crab
description: 8 m/s crosswind from the left, crab approach, de-crab before touchdown, rollout
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
model: {ground_effect: true}
initial:
  condition: flight
  height_m: 30.0          # CG above the runway
  airspeed_mps: 33.0
  gamma_deg: -3.0
  flap_deg: 30.0
  x_m: -396.0             # on the 3 deg glide path to the aim point at x = 150 m
  technique: crab         # trimmed with zero sideslip, heading into the wind
wind:
  steady: {speed_mps: 8.0, from_relative_deg: -90.0}
  shear: {model: none}
controls:
  mode: autoland
  pilot:
    crosswind: {technique: crab, decrab_height_m: 1.2, decrab_time_constant_s: 0.7}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 90.0, stop_hold_s: 2.0}

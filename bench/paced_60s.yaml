# The 8 m/s crosswind landing run for a fixed 60 s of simulated time (no end at the stop):
# the paced-mode benchmark's scenario (bench/bench_graph.py).
schema_version: 1
name: paced_60s
description: crosswind_8mps for 60 s, paced benchmark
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
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 60.0}

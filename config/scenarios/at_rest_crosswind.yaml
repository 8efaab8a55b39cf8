# Parked on the runway, brakes on, engine idle, in a steady 10 m/s crosswind from the left
# for 60 s: the airplane must stay put (JSBSim's aircraft oscillate here,
# JSBSim-Team/jsbsim issue #89 and pull request #1493).
schema_version: 1
name: at_rest_crosswind
description: parked, brakes on, idle, 10 m/s crosswind from the left, 60 s
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0}
initial:
  condition: at_rest
  x_m: 100.0
  flap_deg: 0.0
  throttle: 0.0
  brake: 1.0
wind:
  steady: {speed_mps: 10.0, from_relative_deg: -90.0}
  shear: {model: none}
controls: {mode: fixed}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 60.0}

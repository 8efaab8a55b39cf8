# Autoland in a gusty quartering crosswind: 8 m/s mean wind at 20 ft from 60 deg left of the
# runway heading (7 m/s across, 4 m/s head), MIL-F-8785C Category C shear, Dryden
# turbulence of the intensity the mean wind implies (W20 = 8 m/s, sigma_w = 0.8 m/s) with
# gust angular rates, a fixed seed so the run repeats. Wing-low approach on the 3 deg glide
# path, flare, touchdown upwind main first, rollout with nose-wheel steering to a stop.
schema_version: 1
name: turbulent_landing
description: 8 m/s wind 60 deg left, shear, Dryden turbulence (seed 7), wing-low autoland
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
  steady: {speed_mps: 8.0, from_relative_deg: -60.0}
  shear: {model: category_c}
  turbulence: {intensity: from_steady_wind, seed: 7, angular_rates: true}
controls:
  mode: autoland
  pilot:
    crosswind: {technique: wing_low, wind_filter_s: 3.0}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 90.0, stop_hold_s: 2.0}

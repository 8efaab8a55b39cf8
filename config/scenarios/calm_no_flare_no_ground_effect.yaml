# The reference work's first case: calm air, no flare. Trimmed at -1 deg flight path with
# landing flaps from about 30 m above the runway, controls held fixed to the ground and
# through the roll, ground effect OFF (the pair to calm_no_flare).
schema_version: 1
name: calm_no_flare_no_ground_effect
description: calm air, trimmed -1 deg approach, landing flaps, controls fixed, ground effect off
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
model: {ground_effect: false}
initial:
  condition: flight
  height_m: 30.0          # CG above the runway
  airspeed_mps: 32.0      # about 1.3 Vso with 30 deg flaps
  gamma_deg: -1.0
  flap_deg: 30.0
  x_m: -1250.0            # so the wheels meet the runway past the threshold
controls: {mode: fixed}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 60.0}

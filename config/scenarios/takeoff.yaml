# Take-off from rest at the start of the runway, calm air: brakes released, full power,
# nose-wheel steering and rudder on the centerline, rotation at 28 m/s to 9 deg, lift-off,
# climb-out at 36 m/s with 10 deg of flap, crabbed into any wind, to the end of the run.
schema_version: 1
name: takeoff
description: take-off from rest, calm, rotate at 28 m/s, climb at 36 m/s, flaps 10 deg
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
model: {ground_effect: true}
initial:
  condition: at_rest
  x_m: 20.0               # 20 m past the runway start, on the centerline
  flap_deg: 10.0
  throttle: 0.0
  brake: 1.0
controls:
  mode: takeoff
  pilot:
    takeoff:
      throttle: 1.0
      rotate_speed_mps: 28.0
      rotation_pitch_deg: 9.0
      climb_speed_mps: 36.0
      climb_out_height_m: 3.0
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 50.0}

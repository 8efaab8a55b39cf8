# Test fixture: the JSBSim ground-reaction "tripod" (JSBSim-Team/jsbsim tests/tripod.xml, the
# model of its tests/TestGndReactions.py) in this simulator's format, for
# test/core/test_gear_static.py. Weight 3000 lbf, inertias 1 slug ft2, no aerodynamics, no
# engine, no point masses. Three contacts 0.2 ft below the CG at x, y = (1.0, 0) ft and
# (-0.5, +-1.0) ft, each with a 10000 lbf/ft spring (here the tire). JSBSim's contacts are bare
# springs; here each tire is in series with an oleo strut, made short and stiff (isothermal gas
# spring, 2 kN preload over a 10 mm gas column: about 1 MN/m at the static load, but still off
# its top stop) so that the tire is the spring. The load each contact carries is statically
# determinate and does not depend on the springs.
# Units: 3000 lbf = 1360.7771 kg; 1 ft = 0.3048 m; 10000 lbf/ft = 145939.03 N/m;
# 1 slug ft2 = 1.35582 kg m2.
schema_version: 1
name: core_tripod
aero_database: core_zero_aero.yaml
geometry: {wing_area_m2: 1.0, wing_span_m: 1.0, mean_chord_m: 1.0}
mass:
  mass_kg: 1360.7771
  inertia_kgm2: {xx: 1.35582, yy: 1.35582, zz: 1.35582}
controls:
  elevator: {min: -0.4, max: 0.4, rate_per_s: 1.0}
  aileron: {min: -0.4, max: 0.4, rate_per_s: 1.0}
  rudder: {min: -0.4, max: 0.4, rate_per_s: 1.0}
  flap: {min: 0.0, max: 0.5, rate_per_s: 1.0}
  throttle: {min: 0.0, max: 1.0, rate_per_s: 1.0}
  nose_wheel_steering: {min: -0.3, max: 0.3, rate_per_s: 1.0}
gear:
  - name: nose
    contact_point_m: [0.3048, 0.0, 0.06096]
    strut: &gas
      stroke_m: 0.009
      pneumatic_area_m2: 1.0e-3
      gas_pressure_extended_pa: 2.0e6
      gas_volume_m3: 1.0e-5
      polytropic_exponent: 1.0
      orifice_compression_n_s2_per_m2: 1000.0
      orifice_rebound_n_s2_per_m2: 1000.0
      damping_linear_n_s_per_m: 1000.0
      seal_friction_fraction: 0.0
    tire: &spring
      stiffness_n_per_m: 145939.03
      damping_n_s_per_m: 14593.9
      bottoming_deflection_m: 0.5
      bottoming_stiffness_n_per_m: 1.0e6
    friction: &fric
      mu_peak: 0.1
      mu_rolling: 0.1
      mu_brake: 0.1
      cornering_per_rad: 5.0
      relaxation_lateral_m: 0.2
      longitudinal_stiffness: 5.0
      relaxation_longitudinal_m: 0.2
      damping_s_per_m: 0.0
  - name: left
    contact_point_m: [-0.1524, -0.3048, 0.06096]
    strut: *gas
    tire: *spring
    friction: *fric
  - name: right
    contact_point_m: [-0.1524, 0.3048, 0.06096]
    strut: *gas
    tire: *spring
    friction: *fric

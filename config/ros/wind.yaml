# Parameters of the wind node (terminal_sim_ros/nodes/wind_node.py), ROS 2 params-file form:
#   ros2 run terminal_sim_ros wind_node --ros-args --params-file config/ros/wind.yaml
# The node answers every /aircraft/odom + /aircraft/airspeed pair of a stamp with
# /wind/velocity and /wind/angular_rate of that stamp (the scenario's wind model, one call
# per control period, as the offline runner). Values shown are the defaults.
wind_node:
  ros__parameters:
    # Scenario name (config/scenarios/<name>.yaml) or file path: its wind (steady, shear,
    # turbulence, gusts) and runway heading. Must be the dynamics node's scenario.
    scenario: crosswind_8mps
    # Integration step of the dynamics node (s): the stamps are on its grid k * dt_s, which
    # gives the model the same times as the offline run. 0.0: the scenario's run.dt_s.
    dt_s: 0.0
    # Seed of the Dryden turbulence random stream (0 .. 2^63-1); -1: the scenario's seed.
    turbulence_seed: -1
    # Before the first answer, wait until /wind/velocity and /wind/angular_rate each have
    # this many matched subscriptions (dynamics node + recorder), so they are recorded.
    min_subscribers: 1
    # Longest wait for those subscribers (s); then the node answers anyway (counted as
    # answered_without_subscribers on /diagnostics).
    discovery_timeout_s: 10.0
    # Period of the /diagnostics status (s, wall clock); 0.0: none.
    diagnostics_period_s: 1.0

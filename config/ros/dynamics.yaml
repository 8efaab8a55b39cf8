# Parameters of the dynamics node (terminal_sim_ros/nodes/dynamics_node.py), with their
# defaults. The node owns simulation time: it publishes /clock and the airplane's state once
# per control period of the scenario, and steps the physics in paced or lockstep time.
# Use: dynamics_node --ros-args --params-file config/ros/dynamics.yaml -p scenario:=...
# Floats must be written with a decimal point (ROS parameters are typed).
dynamics_node:
  ros__parameters:
    # scenario name (config/scenarios/<name>.yaml) or path of a scenario file
    scenario: crosswind_8mps
    # paced: one control period per control_period_s / real_time_factor of wall time, with
    # the latest valid command and wind (zero-order hold);
    # lockstep: a period only after a valid command stamped with the period start (and,
    # with use_wind_topic, both wind messages of that stamp) arrived
    mode: paced
    # paced: simulated seconds per wall second (0.01 .. 100)
    real_time_factor: 1.0
    # lockstep: wall seconds to wait for the answering command/wind; then an ERROR on
    # /diagnostics naming what is missing and exit code 3 (0.01 .. 3600)
    lockstep_timeout_s: 10.0
    # true: air-mass velocity from /wind/velocity and gust rates from /wind/angular_rate
    # (the wind node); false: the scenario's wind evaluated in-process (same wind_step)
    use_wind_topic: false
    # a command stamped earlier than sim time minus this is stale and rejected (s, sim time)
    command_stale_s: 0.5
    # paced: WARN 'no command for X s' after this long without a valid command (s, sim time)
    command_timeout_s: 1.0
    # before the first publication: matched subscriptions every state topic needs
    min_subscribers: 0
    # before the first publication: matched subscriptions /aircraft/odom needs (one per
    # consumer: wind node, autoland node or external autopilot, recorder)
    min_odom_subscribers: 1
    # wall seconds to wait for those subscribers (and, lockstep, for a publisher of
    # /controls/command and of the wind topics); then an ERROR and exit code 3
    discovery_timeout_s: 30.0
    # wall seconds the matches must hold before the first publication (a match can be seen
    # before the reader side is ready)
    discovery_grace_s: 0.5
    # simulated duration (s); <= 0: the scenario's run.duration_s
    duration_s: 0.0
    # wall seconds between /diagnostics statuses (0.05 .. 60)
    diagnostics_period_s: 1.0
    # true: start when discovery is done; false: start paused, until ~/pause is called
    # with data false
    autostart: true
    # write the run summary (the JSON of terminal-sim sim --json) to this file at the end;
    # '' for none
    summary_file: ''
    # publish /clock, the graph's simulation time; false for every airplane but one when
    # several (each in its namespace) share a graph: ROS has one /clock per graph
    publish_clock: true
    # at the end (or on an error): wall seconds to wait for the last /diagnostics status and
    # states to be acknowledged by their subscribers (a sparse topic's ack can take ~1.5 s)
    exit_ack_timeout_s: 2.0

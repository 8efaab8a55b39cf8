# Parameters of the controller node (terminal_sim_ros/nodes/controller_node.py), ROS 2
# params-file form:
#   ros2 run terminal_sim_ros controller_node --ros-args --params-file config/ros/controller.yaml
# The node answers every complete state of a stamp (odom, airspeed, accel, surfaces, struts,
# each gear wrench) with /controls/command of that stamp: the commands of a Python controller
# object (command(obs), the same object terminal_sim_ros.simulate flies offline), and
# publishes /autoland/mode (latched) on every change of the controller's mode attribute, if
# it has one. Values shown are the defaults.
controller_node:
  ros__parameters:
    # Scenario name (config/scenarios/<name>.yaml) or file path: its airplane (gear legs,
    # atmosphere) and time grid; the dynamics node's scenario.
    scenario: crosswind_8mps
    # The controller: MODULE:CLASS or FILE.py:CLASS, made with no arguments. Empty: the
    # scenario's autoland (what autoland_node runs).
    controller: ''
    # Integration step of the dynamics node (s): the stamps are on its grid k * dt_s, which
    # gives the law the same times as the offline run. 0.0: the scenario's run.dt_s.
    dt_s: 0.0
    # Before the first answer, wait until /controls/command has this many matched
    # subscriptions (dynamics node + recorder), so the first command is recorded.
    min_subscribers: 1
    # Longest wait for those subscribers (s); then the node answers anyway (counted as
    # answered_without_subscribers on /diagnostics).
    discovery_timeout_s: 10.0
    # Period of the /diagnostics status (s, wall clock); 0.0: none.
    diagnostics_period_s: 1.0

# recorder_node: record topics to a rosbag2-compatible MCAP bag (raw CDR, zstd chunks).
#   recorder_node --ros-args --params-file config/ros/recorder.yaml -p output:=my_flight
# Every parameter with its default. Parameters are read once, at start.
/**:
  ros__parameters:
    # The graph runs on the dynamics node's /clock; the node clock (stamp_source clock, and
    # messages without a stamp) then follows simulation time, as with rosbag2 --use-sim-time.
    use_sim_time: true
    # Bag directory to create (like ros2 bag record -o); required, must not exist.
    output: ''
    # Topics to record; empty: all discovered topics (every discovery_period_s), minus
    # exclude_topics and hidden topics (a path segment starting with '_').
    topics: []
    # Not recorded when recording all topics (per-node log and parameter traffic).
    exclude_topics: ['/rosout', '/parameter_events']
    # Scenario name or file: subscribe up front to every contract topic of its airplane, so
    # nothing is lost before discovery; the dynamics node waits for this subscriber.
    # Empty: none.
    contract_scenario: ''
    # Log time: clock (the receive time on the node clock, rosbag2's rule; simulation time
    # under use_sim_time, fed from the recorded /clock), header (the message's header stamp
    # when within stamp_tolerance_s of the node clock, else the clock: live bags then match
    # offline bags) or receive (rmw receive time). Per-topic log times never go back.
    stamp_source: clock
    # A header stamp further than this (s) from the node clock is counted per topic on
    # /diagnostics (stamp_far) and never used as a log time.
    stamp_tolerance_s: 1.0
    # keep_last depth of every subscription (a deep queue rides out short stalls).
    qos_depth: 1000
    # Uncompressed bytes per MCAP chunk: a killed recorder loses at most the open chunk.
    chunk_size: 1048576
    # zstd chunk compression.
    compress: true
    # Stop after this many messages (0: no limit).
    max_messages: 0
    # Stop after this many seconds, steady clock (0: no limit).
    duration_s: 0.0
    # Topic discovery period, s (steady clock; rosbag2 uses 0.1 s).
    discovery_period_s: 0.1
    # /diagnostics period, s (steady clock).
    diagnostics_period_s: 1.0
    # Warn about listed topics still not seen after this many seconds.
    missing_warning_s: 5.0

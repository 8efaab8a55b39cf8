# replay_node: publish a bag's messages again, raw, with their recorded timing and QoS.
#   replay_node --ros-args --params-file config/ros/replay.yaml -p bag:=my_flight
# Every parameter with its default. Parameters are read once, at start.
/**:
  ros__parameters:
    # The player is a time source (it republishes the recorded /clock), not a sim-time user.
    use_sim_time: false
    # Bag directory or .mcap file to play; required. A cut-off bag (recorder killed) plays
    # up to its last complete chunk.
    bag: ''
    # Playback speed factor; 0: as fast as possible, order kept (no pacing, so slow
    # subscribers may lose messages).
    rate: 1.0
    # Topics to play; empty: every topic of the bag.
    topics: []
    # Play again from the start at the end, without end (no exit).
    loop: false
    # Publish /clock with the playback time when the bag has no /clock of its own (a
    # recorded /clock is always republished, never a second, synthesized one).
    publish_clock: false
    # Synthesized /clock messages per wall second.
    clock_rate_hz: 100.0
    # Wait for the ~/resume service (std_srvs/Trigger) before playing; ~/pause pauses.
    start_paused: false
    # Start only when every played topic has this many matched subscriptions (0: at once).
    min_subscribers: 0
    # Exit with code 3 when subscribers are still missing after this many seconds.
    discovery_timeout_s: 10.0
    # Wait this many seconds more once matched (the count can run ahead of delivery).
    match_grace_s: 0.5
    # Wait this many seconds before playing (after matching).
    start_delay_s: 0.0
    # Poll instead of sleeping for this many seconds before each publish time (a sleeping
    # thread wakes 0.1-0.2 ms late on a loaded machine); 0: sleep only.
    spin_wait_s: 0.0003
    # keep_last depth of every publisher (DDS does not record a writer's depth).
    qos_depth: 1000
    # At the end, wait up to this many seconds for reliable subscribers to acknowledge.
    ack_timeout_s: 5.0
    # /diagnostics period, s (steady clock).
    diagnostics_period_s: 1.0

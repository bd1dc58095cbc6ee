# explorer_node parameters (ros2 param describe explorer <name> shows each one's meaning).
explorer:
  ros__parameters:
    default_strategy: nearest_unvisited   # walking_value (the paper's), nearest_unvisited, frontier
                                          # (a goal may also name the searches semantic, rescan)
    seed: 0                               # random tie-breaks of the strategies
    feedback_rate: 10.0                   # [Hz] Explore feedback
    publish_rate: 5.0                     # [Hz] /map and /esni/objects while exploring
    move_timeout: 5.0                     # [s] per /esni/sim/move call
    sim_wait: 10.0                        # [s] a goal waits this long for the sim
    move_service: esni/sim/move
    knowledge_base: ''                    # YAML for the semantic search ('' = the shipped one)
    memory_file: ''                       # .npz kept across restarts ('' = not kept)
    memory_save_period: 1.0               # [s] between timed saves; 50 observations also save

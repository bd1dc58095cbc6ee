# Parameters of the navigator node (esni_navigator navigator_node, node name `navigator`).
navigator:
  ros__parameters:
    planner: esni            # goals without a planner: esni (the paper's) or astar
    section_goal: inside     # section targets: inside (deepest cell) or nearest (to the robot)
    move_timeout: 5.0        # longest wait for esni/sim/move to appear or answer [s]
    max_replans: 10          # replans (refused moves, maps that block the path, objects moved) before a goal ends BLOCKED
    feedback_rate: 10.0      # highest rate of action feedback [Hz]
    input_wait: 2.0          # a goal waits this long for its inputs: map, pose, sections, target [s]
    step_delay: 0.0          # pause after each move, to watch the robot [s]

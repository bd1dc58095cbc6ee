# Parameters of the commander node (esni_language commander_node, node name `commander`).
commander:
  ros__parameters:
    queue_size: 10                  # most commands waiting behind the running task
    default_user_place: living_room  # where the user is until they say ("I am in the bedroom")
    planner: ''                     # navigate goals: esni or astar; empty: the navigator's default
    explore:
      max_steps: 2000               # step budget of a find's exploration [steps]
      strategy: frontier            # a find's strategy when the explorer does not know find.strategy; '': the explorer's default
      memory_wait: 2.0              # wait for an object the exploration saw to reach esni/objects [s]
    find:
      strategy: semantic            # explore strategy of a find's search: semantic (likeliest places first), rescan, frontier; '': explore.strategy
      max_searches: 3               # searches again for an object found gone on the way (someone moved it) before the step fails
    doors:
      wait: 30.0                    # a goal behind a closed door (DOOR_CLOSED) is tried again this long; cancel ends the wait at once [s]
      retry_period: 5.0             # between those tries [s]
    min_confidence: 0.75            # least segmentation confidence in a room to go there; below: refused [1]
    hands_wait: 1.0                 # longest lag of the gripper's report (esni/held); longer disagreement: believed [s]
    timeouts:
      server: 5.0                   # wait for an action server or service to appear [s]
      service: 5.0                  # pickup/drop answer, goal acceptance, cancel [s]
      navigate: 300.0               # longest navigate goal [s]
      explore: 600.0                # longest explore goal [s]
    confirm:                        # ask back instead of guessing (yes / no / a correction)
      enabled: true                 # false: act on every command as understood
      min_speech_confidence: 0.55   # least hearing confidence (esni/heard) to act without asking [1]
      min_parse_confidence: 0.9     # least intent probability of the parse to act without asking [1]
      timeout: 30.0                 # a question unanswered this long: refused, nothing done [s]
    knowledge_base: ''              # knowledge base YAML; empty: the one shipped with esni_core
    corpus: ''                      # command corpus YAML; empty: the one shipped with esni_language

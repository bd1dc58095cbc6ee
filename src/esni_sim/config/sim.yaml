# Parameters of the simulator node (esni_sim sim_node, node name `sim`).
sim:
  ros__parameters:
    home: paper          # built-in home (paper, flat, house) or the path of a home YAML file
    seed: 0              # seed for sampled objects (and for esni/sim/reset with seed -1)
    sensor_radius: 3.0   # Euclidean sensing radius [cells], > 0
    spawn: []            # robot start cell [x, y] [cells]; empty: the home's spawn
    objects: home        # home: objects from the home file; sampled: from the knowledge base
    # A home that changes (esni_sim.household; off by default). Every change is published
    # on esni/sim/events (ground truth: viewers and evaluation, never agents). All read-only.
    changes:
      enabled: false     # the random household below; a script runs whenever it is given
      seed: 0            # seed of the random household: the same seed and steps, the same changes
      move_rate: 0.002   # P(a person moves one random movable object, never the held one) per step
      door_rate: 0.001   # P(a random door closes or opens) per step
      reopen_rate: 0.0   # P(a door the household closed opens again) per step; 0: door_rate only
      tick_period: 0.5   # the household goes on while the robot stands still: a step per [s]
      anywhere: 0.1      # P(the object goes to a uniform room, not one by knowledge-base weight)
      doors: []          # doors that may change at random (e.g. 'bedroom|kitchen'); empty: all
      # Scripted events, each 'at step S: <event>' (S = successful moves since the reset):
      #   move cup to bedroom | move 4 to 12 7 | close door bedroom|kitchen | open door ...
      # e.g. script: ['at step 40: close door bedroom|kitchen', 'at step 90: move cup to bedroom']
      script: []

# Parameters of the simulator node (esni_sim sim_node, node name `sim`).
sim:
  ros__parameters:
    home: paper          # built-in home (paper, flat, house) or the path of a home YAML file
    seed: 0              # seed for sampled objects (and for esni/sim/reset with seed -1)
    sensor_radius: 3.0   # Euclidean sensing radius [cells], > 0
    spawn: []            # robot start cell [x, y] [cells]; empty: the home's spawn
    objects: home        # home: objects from the home file; sampled: from the knowledge base

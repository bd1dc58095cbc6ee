# Parameters of the segmentation node (esni_segmentation segmentation_node, node name
# `segmentation`). Every parameter can be changed at run time (ros2 param set).
segmentation:
  ros__parameters:
    method: joint            # joint (open plan split, rooms named for the whole home), rooms
                             # (geometric rooms, each named alone) or voting (the paper's)
    voting:
      discount: 10.0         # N: votes through a wall count weight / (N d^2), >= 1
      sight_range: 64.0      # longest line of sight [cells]; 0 = unlimited
    rooms:                   # the geometric rooms (rooms and joint)
      min_room_size: 16      # smaller rooms merge into a neighbour [cells]
      min_core: 4            # a distance-transform part smaller than this is no room [cells]
      empty_rooms: vote      # rooms only: a room without objects: vote (majority) or none
    joint:
      split: true            # split a room holding two sections with no wall between them
      min_part_m2: 2.5       # the smallest part a room is split into [m^2]
    max_rate: 2.0            # most recomputations per second [Hz]
    corrections_file: ''     # the person's room corrections (YAML; esni/correct_sections);
                             # '' = not kept. ./esni up keeps them in its state dir.

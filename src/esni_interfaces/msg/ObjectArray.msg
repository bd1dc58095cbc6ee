# A set of objects, e.g. the robot's object memory (last cell seen per object id).

std_msgs/Header header  # frame_id: map
Object[] objects

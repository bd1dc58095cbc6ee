# What the robot perceives after one step: the cells within its sensing radius that it
# can see (line of sight not through a wall) and the objects on them.

std_msgs/Header header   # frame_id: map
nav_msgs/MapMetaData info  # geometry of the grid the cells index (no map values);
                           # map_load_time: when this world began (sim start or last reset)
uint32 step              # steps taken since the last reset [steps]
Cell robot               # the robot's cell
float32 sensor_radius    # Euclidean sensing radius [cells]
Cell[] free_cells        # seen cells the robot can walk on
Cell[] occupied_cells    # seen walls and furniture
Object[] objects         # objects on the seen cells

# An object in a home: what it is, where it lies and whether the robot can carry it.

string name      # knowledge-base name, lower snake_case (e.g. banana, gas_cooker)
uint32 id        # stable id, unique within one world, starting at 1
Cell cell        # the cell it lies on (furniture occupies this cell)
bool movable     # true if the robot can pick it up
string category  # knowledge-base category (e.g. fruit); empty if none
# What the robot's memory knows of it (esni/objects); zero in the sim's own messages.
uint32 last_seen_step            # the sim step at which the robot last saw it [steps]; 0: not said
builtin_interfaces/Time last_seen  # when the robot last saw it (its observation's stamp)
bool gone                        # the robot has since seen `cell` without it: not there any more

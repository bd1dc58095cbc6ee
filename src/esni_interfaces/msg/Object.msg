# An object in a home: what it is, where it lies and whether the robot can carry it.

string name      # knowledge-base name, lower snake_case (e.g. banana, gas_cooker)
uint32 id        # stable id, unique within one world, starting at 1
Cell cell        # the cell it lies on (furniture occupies this cell)
bool movable     # true if the robot can pick it up
string category  # knowledge-base category (e.g. fruit); empty if none

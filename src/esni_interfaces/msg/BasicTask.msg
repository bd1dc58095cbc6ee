# One basic task of a task plan, as in the paper: find, navigate, pickup, drop.

uint8 FIND=1      # locate an object (memory first, then explore)
uint8 NAVIGATE=2  # go to a section, an object or a remembered place
uint8 PICKUP=3    # pick up an object next to the robot
uint8 DROP=4      # put down what the robot holds
uint8 action

# What target names.
uint8 TARGET_OBJECT=1   # an object name or category (banana, fruit)
uint8 TARGET_SECTION=2  # a section name (bedroom)
uint8 TARGET_USER=3     # where the user is (resolved at execution)
uint8 TARGET_ORIGIN=4   # the cell an object was first picked up from ("cloth origin")
uint8 target_type
string target           # object, category or section name (for ORIGIN: the object name)
string text             # human-readable form, e.g. "navigate(banana)"

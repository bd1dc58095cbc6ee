# A change the simulated household made to the world (esni/sim/events): ground truth, for
# viewers and evaluation only. Agents never read it, as with esni/sim/ground_truth.

uint8 MOVED=1   # a person moved an object from from_cell to to_cell
uint8 CLOSED=2  # a door closed: its cells are walls for motion and sight
uint8 OPENED=3  # a door opened again

std_msgs/Header header  # frame_id: map
uint32 step             # the world's step when it happened [steps]
uint8 kind              # MOVED, CLOSED or OPENED
Object object           # MOVED: the object, as it lies now (cell == to_cell)
Cell from_cell          # MOVED: where it lay before
Cell to_cell            # MOVED: where it lies now
string door             # CLOSED / OPENED: the door's name, "<section>|<section>" (e.g. kitchen|hall)
Cell[] door_cells       # CLOSED / OPENED: the cells of the doorway
bool scripted           # from the changes.script parameter, not the random household
string text             # the event for people ("the cup (id 4) moved from the kitchen to the bedroom")

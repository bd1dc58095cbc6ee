# A section (room kind) for every known free cell, laid out like nav_msgs/OccupancyGrid.

# Value of data[] for a cell with no section (unknown, wall or furniture).
int16 NO_SECTION=-1

std_msgs/Header header       # frame_id: map
nav_msgs/MapMetaData info    # same geometry as the /map it was computed from
string method                # segmentation method that produced it (voting, rooms)
string[] names               # section names; data[] value i means names[i] (e.g. bedroom_2)
float32[] confidence         # how sure the method is of names[i], in [0, 1] [1]; parallel to
                             # names, or empty when the method does not say (voting)
string[] given_names         # a name the person gave names[i] ("Anna's room"), or ''; parallel
                             # to names, or empty when no room has one (CorrectSections)
int16[] data                 # row-major labels, index y * width + x; NO_SECTION or an index

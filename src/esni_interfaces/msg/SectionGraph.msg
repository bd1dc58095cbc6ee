# The unweighted section connectivity graph: which sections the robot can pass between.

std_msgs/Header header  # frame_id: map
string[] sections       # every section, also ones without neighbours
SectionEdge[] edges     # each adjacent pair once

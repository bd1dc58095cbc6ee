# A parsed command: its contextual query (paper) and the basic tasks that carry it out.

std_msgs/Header header
string command      # the text as the user said or typed it
string query        # contextual query class: Bring, Navigate, Find or Swap
string[] args       # query arguments, e.g. [banana, bedroom]
BasicTask[] steps   # basic tasks in execution order

"""ESNI's shared core: homes, the knowledge base and grid geometry, with no ROS imports."""

"""The ROS side shared by ESNI's nodes: QoS, message conversions, parameters, main() and tests."""

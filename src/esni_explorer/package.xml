<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>esni_explorer</name>
  <version>0.1.0</version>
  <description>
    Exploration of an unseen home: the agent's memory (occupancy grid from observations,
    walking values, remembered objects), exploration strategies (the paper's walking-value
    rule, nearest-unvisited, frontier), the paper's exploration experiment and the
    explorer node (/esni/explore action, /map and /esni/objects).
  </description>
  <maintainer email="maintainers@esni-robotics.org">ESNI maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>esni_core</exec_depend>
  <exec_depend>esni_interfaces</exec_depend>
  <exec_depend>esni_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

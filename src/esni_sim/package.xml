<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>esni_sim</name>
  <version>0.1.0</version>
  <description>
    The simulated ESNI grid robot: a pure-Python World (home grid, ground-truth sections,
    objects, motion, line-of-sight perception, pickup and drop) and sim_node, its ROS
    interface (map, pose, observation topics; move, pickup, drop, reset, ground truth).
  </description>
  <maintainer email="maintainers@esni-robotics.org">ESNI maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>esni_core</exec_depend>
  <exec_depend>esni_interfaces</exec_depend>
  <exec_depend>esni_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

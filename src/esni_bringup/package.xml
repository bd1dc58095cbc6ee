<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>esni_bringup</name>
  <version>0.1.0</version>
  <description>
    ESNI bringup: the `esni` command line (demo, up, say, evaluate, experiments), the graph
    description and params files, a ROS 2 launch file, and a ros2cli stand-in for
    machines where ROS 2 comes from PyPI wheels.
  </description>
  <maintainer email="maintainers@esni-robotics.org">ESNI maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosidl_adapter</exec_depend>
  <exec_depend>rosidl_parser</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>esni_core</exec_depend>
  <exec_depend>esni_interfaces</exec_depend>
  <exec_depend>esni_ros</exec_depend>
  <exec_depend>esni_sim</exec_depend>
  <exec_depend>esni_explorer</exec_depend>
  <exec_depend>esni_segmentation</exec_depend>
  <exec_depend>esni_navigator</exec_depend>
  <exec_depend>esni_language</exec_depend>
  <exec_depend>esni_commander</exec_depend>
  <exec_depend>esni_web</exec_depend>
  <exec_depend>esni_eval</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- From PyPI (pinned in requirements.txt), for `esni record` / `esni replay`. -->
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-mcap-ros2-support-pip</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

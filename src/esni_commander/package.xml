<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>esni_commander</name>
  <version>0.1.0</version>
  <description>
    ESNI's task execution: the commander node takes commands (/esni/command, the
    /esni/execute action), has esni_language parse them into basic-task plans, queues them
    and carries each one out through the explorer, navigator and simulator interfaces,
    reporting /esni/task_status and a sentence on /esni/reply.
  </description>
  <maintainer email="maintainers@esni-robotics.org">ESNI maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>esni_core</exec_depend>
  <exec_depend>esni_interfaces</exec_depend>
  <exec_depend>esni_ros</exec_depend>
  <exec_depend>esni_language</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

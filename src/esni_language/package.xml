<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>esni_language</name>
  <version>0.1.0</version>
  <description>
    ESNI's instruction layer: a typed or spoken command is normalised, tokenised and tagged
    with NLTK, mapped to a contextual query (Bring, Navigate, Find, Swap) or refused with a
    reason, and turned into the paper's sequence of basic tasks. Also the parser node
    (/esni/parse_command) and the speech node (pocketsphinx, audio to /esni/command).
  </description>
  <maintainer email="maintainers@esni-robotics.org">ESNI maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>esni_core</exec_depend>
  <exec_depend>esni_interfaces</exec_depend>
  <exec_depend>esni_ros</exec_depend>
  <exec_depend>python3-nltk</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- speech_node also needs pocketsphinx 5 (PyPI, ships the en-US model; pinned in the
       workspace requirements.txt); sounddevice for a live microphone is optional. -->

  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <!-- speech tests synthesise commands with espeak-ng (apt) -->
  <test_depend>espeak-ng</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

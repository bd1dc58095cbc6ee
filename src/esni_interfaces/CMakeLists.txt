cmake_minimum_required(VERSION 3.8)
project(esni_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(nav_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Cell.msg"
  "msg/Object.msg"
  "msg/ObjectArray.msg"
  "msg/Observation.msg"
  "msg/SectionMap.msg"
  "msg/SectionEdge.msg"
  "msg/SectionGraph.msg"
  "msg/BasicTask.msg"
  "msg/TaskPlan.msg"
  "msg/TaskStatus.msg"
  "msg/Utterance.msg"
  "msg/WorldEvent.msg"
  "srv/Move.srv"
  "srv/Pickup.srv"
  "srv/Drop.srv"
  "srv/Reset.srv"
  "srv/GetGroundTruth.srv"
  "srv/Change.srv"
  "srv/ParseCommand.srv"
  "srv/CorrectSections.srv"
  "action/Explore.action"
  "action/Navigate.action"
  "action/ExecuteTask.action"
  DEPENDENCIES builtin_interfaces std_msgs nav_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)

if(BUILD_TESTING)
  find_package(ament_cmake_pytest REQUIRED)
  ament_add_pytest_test(test_interfaces test/test_interfaces.py TIMEOUT 120)
endif()

ament_package()

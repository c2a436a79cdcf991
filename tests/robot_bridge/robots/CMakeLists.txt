# Tests of the robot drivers and the robot config.
add_executable(sam_bridge_robots_tests
  robot_config_test.cpp
  robot_driver_test.cpp
)
target_link_libraries(sam_bridge_robots_tests PRIVATE sam_bridge_robots GTest::gtest_main)
gtest_discover_tests(sam_bridge_robots_tests TEST_PREFIX "robot_bridge.robots." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robot_bridge)

# Tests of the waypoint controller, closed over the simulated robot.
add_executable(sam_bridge_control_tests waypoint_controller_test.cpp)
target_link_libraries(sam_bridge_control_tests PRIVATE sam_bridge_control sam_bridge_fake_world GTest::gtest_main)
gtest_discover_tests(sam_bridge_control_tests TEST_PREFIX "robot_bridge.control." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS robot_bridge)

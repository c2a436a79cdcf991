# Tests of the fake world's parts: the world itself (its physics plant, frames on its clock, cubes
# taken away), the simulated robot and its kinematic plant, the synthetic camera and station.
add_executable(sam_bridge_fake_world_tests
  fake_world_test.cpp
  simulated_diff_drive_robot_test.cpp
  synthetic_station_test.cpp
  synthetic_tabletop_camera_test.cpp
)
target_link_libraries(sam_bridge_fake_world_tests PRIVATE sam_bridge_fake_world sam_bridge_stations_test_support
                                                  GTest::gtest_main)
gtest_discover_tests(sam_bridge_fake_world_tests TEST_PREFIX "robot_bridge.fake_world." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 LABELS robot_bridge)

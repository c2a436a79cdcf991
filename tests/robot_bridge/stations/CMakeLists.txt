# The stations: Reset/Step of a fake-world station in process (its robot simulated, or a Vector
# behind the fake gateway), sam_robot_bridge --fake-world as a real process played by a scripted
# gRPC client (on the simulated clock and with --real-time), and sam_robot_bridge with a real
# station whose Vector is the fake gateway and whose camera is a recording. The support library's
# empty SmallEmpty table serves the fake world's tests too.
add_library(sam_bridge_stations_test_support STATIC push_script.cpp small_empty_table.cpp)
target_include_directories(sam_bridge_stations_test_support PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_stations_test_support PUBLIC sam_bridge_stations sam_sim)

add_executable(sam_bridge_stations_tests
  camera_station_hardware_test.cpp
  example_config_test.cpp
  mirror_table_test.cpp
  tracked_station_control_test.cpp
  tracked_station_test.cpp)
target_link_libraries(sam_bridge_stations_tests PRIVATE sam_bridge_built_in_stations sam_bridge_stations_test_support
                                                sam_fake_vector_gateway GTest::gtest_main)
target_compile_definitions(sam_bridge_stations_tests PRIVATE
  SAM_BRIDGE_EXAMPLES="${SAM_SOURCE_ROOT}/robot_bridge/examples")
gtest_discover_tests(sam_bridge_stations_tests TEST_PREFIX "robot_bridge.stations." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 LABELS robot_bridge)

add_executable(sam_robot_bridge_process_tests
  sam_robot_bridge_process_test.cpp
  sam_robot_bridge_recorded_station_test.cpp
  sam_robot_bridge_vector_test.cpp
  vector_station_folder.cpp)
target_link_libraries(sam_robot_bridge_process_tests PRIVATE sam_bridge_stations_test_support sam_bridge_fake_world
                                                     sam_env_service sam_server_harness sam_env_client sam_pictures
                                                     sam_fake_vector_gateway opencv_imgcodecs opencv_imgproc
                                                     GTest::gtest_main)
target_compile_definitions(sam_robot_bridge_process_tests PRIVATE
  SAM_ROBOT_BRIDGE_BINARY="$<TARGET_FILE:sam_robot_bridge>" SAM_BRIDGE_EXAMPLES="${SAM_SOURCE_ROOT}/robot_bridge/examples")
add_dependencies(sam_robot_bridge_process_tests sam_robot_bridge)
gtest_discover_tests(sam_robot_bridge_process_tests TEST_PREFIX "robot_bridge.stations." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS robot_bridge)

# sam_eval through the bridge: only with the learner.
if(TARGET sam_eval)
  add_executable(sam_eval_through_bridge_tests sam_eval_through_bridge_test.cpp)
  target_link_libraries(sam_eval_through_bridge_tests PRIVATE sam_env_service sam_server_harness GTest::gtest_main)
  target_compile_definitions(sam_eval_through_bridge_tests PRIVATE
    SAM_ROBOT_BRIDGE_BINARY="$<TARGET_FILE:sam_robot_bridge>" SAM_EVAL_BINARY="$<TARGET_FILE:sam_eval>")
  add_dependencies(sam_eval_through_bridge_tests sam_robot_bridge sam_eval)
  gtest_discover_tests(sam_eval_through_bridge_tests TEST_PREFIX "robot_bridge.stations." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS robot_bridge)
endif()

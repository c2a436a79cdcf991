# Tests of the robot drivers and the robot config; the Vector driver against an in-process fake
# ExternalInterface server (TLS with a certificate made by OpenSSL in the test).
find_package(OpenSSL REQUIRED)

add_executable(sam_bridge_robots_tests
  fake_vector_server.cpp
  robot_config_test.cpp
  robot_driver_test.cpp
  self_signed_certificate.cpp
  simulated_diff_drive_robot_test.cpp
  vector_driver_test.cpp
  vector_sdk_config_test.cpp
)
target_link_libraries(sam_bridge_robots_tests PRIVATE sam_bridge_robots sam_vector_proto sam_tls OpenSSL::Crypto GTest::gtest_main)
gtest_discover_tests(sam_bridge_robots_tests TEST_PREFIX "robot_bridge.robots." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS robot_bridge)

# Tests of the robot drivers and the robot config; the Vector driver against an in-process fake
# of the robot's gateway (TLS with a certificate made by OpenSSL in the test), which the station
# and bridge tests use too.
find_package(OpenSSL REQUIRED)

add_library(sam_fake_vector_gateway STATIC fake_vector_server.cpp self_signed_certificate.cpp unauthorized_gateway.cpp)
target_include_directories(sam_fake_vector_gateway PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_fake_vector_gateway PUBLIC sam_vector_proto OpenSSL::SSL OpenSSL::Crypto)

add_executable(sam_bridge_robots_tests
  drive_failure_streak_test.cpp
  robot_config_test.cpp
  robot_driver_test.cpp
  vector_driver_test.cpp
  vector_sdk_config_test.cpp
)
target_link_libraries(sam_bridge_robots_tests PRIVATE sam_bridge_robots sam_fake_vector_gateway sam_tls GTest::gtest_main)
gtest_discover_tests(sam_bridge_robots_tests TEST_PREFIX "robot_bridge.robots." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS robot_bridge)

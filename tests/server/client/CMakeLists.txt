# The client's modules: the wire conversions, and the C++ client against a real sam.v1 server on
# loopback.
add_executable(sam_server_client_tests env_client_test.cpp env_config_wire_test.cpp proto_convert_test.cpp)
target_link_libraries(sam_server_client_tests PRIVATE sam_server_test_support sam_wire GTest::gtest_main)
gtest_discover_tests(sam_server_client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS server)

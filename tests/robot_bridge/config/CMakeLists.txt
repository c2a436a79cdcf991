# Tests of the bridge's one YAML reader (YamlFields) and its one config error type.
add_executable(sam_bridge_config_tests yaml_fields_test.cpp)
target_link_libraries(sam_bridge_config_tests PRIVATE sam_bridge_config GTest::gtest_main)
gtest_discover_tests(sam_bridge_config_tests TEST_PREFIX "robot_bridge.config." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS robot_bridge)

# Tests of the bridge config file's one reader (LoadBridgeConfig, ParseBridgeConfig).
add_executable(sam_bridge_config_file_tests bridge_config_test.cpp)
target_link_libraries(sam_bridge_config_file_tests PRIVATE sam_bridge_config_file GTest::gtest_main)
gtest_discover_tests(sam_bridge_config_file_tests TEST_PREFIX "robot_bridge.config." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 60 LABELS robot_bridge)

# sam_bridge_tool run as a program on files the test writes.
find_package(ZLIB REQUIRED)
add_executable(bridge_tools_sam_bridge_tool_test sam_bridge_tool_test.cpp)
target_include_directories(bridge_tools_sam_bridge_tool_test PRIVATE ${SAM_SOURCE_ROOT})
target_compile_definitions(bridge_tools_sam_bridge_tool_test PRIVATE
  SAM_BRIDGE_TOOL="$<TARGET_FILE:sam_bridge_tool>"
  SAM_VISION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../vision/data")
target_link_libraries(bridge_tools_sam_bridge_tool_test PRIVATE sam_bridge_vision sam_bridge_fake_world
                      nlohmann_json::nlohmann_json ZLIB::ZLIB GTest::gtest GTest::gtest_main)
add_dependencies(bridge_tools_sam_bridge_tool_test sam_bridge_tool)
gtest_discover_tests(bridge_tools_sam_bridge_tool_test TEST_PREFIX "bridge.tools." DISCOVERY_TIMEOUT 60)

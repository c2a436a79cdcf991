# One GoogleTest binary per <module>_test.cpp, linked against the vision library and the fake
# world's synthetic camera, which renders the scenes the tests track.
file(GLOB SAM_BRIDGE_VISION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(test_source ${SAM_BRIDGE_VISION_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  set(target bridge_vision_${test_name})
  add_executable(${target} ${test_source})
  target_include_directories(${target} PRIVATE ${SAM_SOURCE_ROOT})
  target_compile_definitions(${target} PRIVATE SAM_VISION_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_link_libraries(${target} PRIVATE sam_bridge_vision sam_bridge_fake_world opencv_calib3d GTest::gtest
                        GTest::gtest_main)
  gtest_discover_tests(${target} TEST_PREFIX "bridge.vision." DISCOVERY_TIMEOUT 60)
endforeach()

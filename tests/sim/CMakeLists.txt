# One GoogleTest binary per test_<module>.cpp, linked against the simulation library.
file(GLOB SAM_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(test_source ${SAM_SIM_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  set(target sim_${test_name})
  add_executable(${target} ${test_source})
  target_include_directories(${target} PRIVATE ${SAM_SOURCE_ROOT})
  target_link_libraries(${target} PRIVATE sam_sim sam_pictures GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${target} TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
endforeach()

add_test(NAME sim.tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_test.sh
         $<TARGET_FILE:sam_env_tool> $<TARGET_FILE:sam_bench_env>)

# Tests kept beside the module path they cover (tests/server/sim/<module>_test.cpp).
foreach(module environment_golden rewards)
  set(target sim_${module}_test)
  add_executable(${target} ${SAM_SOURCE_ROOT}/tests/server/sim/${module}_test.cpp)
  target_include_directories(${target} PRIVATE ${SAM_SOURCE_ROOT})
  target_link_libraries(${target} PRIVATE sam_sim GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${target} TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
endforeach()

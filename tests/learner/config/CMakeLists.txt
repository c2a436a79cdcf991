add_executable(sam_learner_config_tests epsilon_schedule_test.cpp learner_config_formats_test.cpp learner_config_test.cpp
                                        network_shape_test.cpp)
target_link_libraries(sam_learner_config_tests PRIVATE sam_learner_config GTest::gtest_main)
target_compile_definitions(sam_learner_config_tests PRIVATE SAM_SOURCE_DIR="${SAM_SOURCE_ROOT}"
                           SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>")
add_dependencies(sam_learner_config_tests sam_learner)
gtest_discover_tests(sam_learner_config_tests DISCOVERY_TIMEOUT 60)

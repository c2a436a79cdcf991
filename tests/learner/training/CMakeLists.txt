# Short real training runs: in process, and against real sam_env_server processes.
add_executable(sam_learner_training_tests actor_loop_test.cpp checkpoint_test.cpp evaluation_test.cpp learner_step_test.cpp
                                          policy_behaviour_test.cpp
                                          remote_training_test.cpp run_environments_test.cpp trainer_test.cpp)
target_link_libraries(sam_learner_training_tests PRIVATE sam_training sam_env_service sam_server_harness GTest::gtest_main)
target_compile_definitions(sam_learner_training_tests PRIVATE SAM_ENV_SERVER_BINARY="$<TARGET_FILE:sam_env_server>"
                           SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>")
add_dependencies(sam_learner_training_tests sam_env_server sam_learner)
gtest_discover_tests(sam_learner_training_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

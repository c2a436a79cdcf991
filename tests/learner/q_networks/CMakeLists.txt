add_executable(sam_learner_q_networks_tests authors_train_steps_test.cpp dqn_agent_test.cpp dqn_math_test.cpp
                                            networks_test.cpp torchscript_policy_test.cpp weight_health_test.cpp)
target_link_libraries(sam_learner_q_networks_tests PRIVATE sam_q_networks sam_seeded_train_batches GTest::gtest_main)
target_compile_definitions(sam_learner_q_networks_tests PRIVATE SAM_SOURCE_DIR="${SAM_SOURCE_ROOT}")
gtest_discover_tests(sam_learner_q_networks_tests DISCOVERY_TIMEOUT 60)

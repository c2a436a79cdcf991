# The one vector env and its reconnecting wrapper on fake instances; the server-connection helpers.
add_executable(sam_learner_vector_env_tests vector_env_test.cpp reconnecting_environment_test.cpp
                                            server_connection_test.cpp server_flags_test.cpp)
target_link_libraries(sam_learner_vector_env_tests PRIVATE sam_vector_env CLI11::CLI11 GTest::gtest_main)
gtest_discover_tests(sam_learner_vector_env_tests DISCOVERY_TIMEOUT 60)

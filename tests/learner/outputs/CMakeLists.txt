add_executable(sam_learner_outputs_tests crc32c_test.cpp file_digest_test.cpp metrics_log_test.cpp q_map_picture_test.cpp
                         tensorboard_writer_test.cpp)
target_link_libraries(sam_learner_outputs_tests PRIVATE sam_learner_outputs GTest::gtest_main)
gtest_discover_tests(sam_learner_outputs_tests DISCOVERY_TIMEOUT 60)

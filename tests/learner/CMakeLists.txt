# Learner tests: CPU, small networks, real objects.
if(SAM_BUILD_LEARNER AND TARGET sam_q_networks)
  find_package(Torch REQUIRED)  # imported targets are directory-scoped

  add_executable(sam_learner_torch_tests dqn_torch_test.cpp)
  target_link_libraries(sam_learner_torch_tests PRIVATE sam_q_networks GTest::gtest_main)
  gtest_discover_tests(sam_learner_torch_tests DISCOVERY_TIMEOUT 60)

  add_executable(sam_learner_core_tests replay_buffer_test.cpp learner_config_test.cpp learner_config_formats_test.cpp
                                        logging_test.cpp)
  target_link_libraries(sam_learner_core_tests PRIVATE sam_learner_config sam_replay sam_learner_outputs GTest::gtest_main)
  target_compile_definitions(sam_learner_core_tests PRIVATE SAM_SOURCE_DIR="${SAM_SOURCE_ROOT}"
                             SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>")
  add_dependencies(sam_learner_core_tests sam_learner)
  gtest_discover_tests(sam_learner_core_tests DISCOVERY_TIMEOUT 60)

  add_executable(sam_training_tests training_test.cpp checkpoint_test.cpp)
  target_link_libraries(sam_training_tests PRIVATE sam_training GTest::gtest_main)
  target_compile_definitions(sam_training_tests PRIVATE SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>")
  add_dependencies(sam_training_tests sam_learner)
  gtest_discover_tests(sam_training_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  # The binaries as a user meets them: stdout/stderr, error messages, Ctrl-C.
  add_test(NAME learner.command_line
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.py
            --learner $<TARGET_FILE:sam_learner> --eval $<TARGET_FILE:sam_eval>)
  set_tests_properties(learner.command_line PROPERTIES TIMEOUT 300)

  if(TARGET sam_env_server AND TARGET sam_env_service)
    add_executable(sam_remote_training_tests remote_training_test.cpp secured_server_test.cpp)
    target_link_libraries(sam_remote_training_tests PRIVATE sam_training sam_env_service sam_server_harness GTest::gtest_main)
    target_compile_definitions(sam_remote_training_tests PRIVATE SAM_ENV_SERVER_BINARY="$<TARGET_FILE:sam_env_server>"
                               SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>" SAM_EVAL_BINARY="$<TARGET_FILE:sam_eval>")
    add_dependencies(sam_remote_training_tests sam_env_server sam_learner sam_eval)
    gtest_discover_tests(sam_remote_training_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endif()

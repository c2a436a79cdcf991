# sam_learner and sam_eval as a user meets them: a secured server, stdout/stderr, error
# messages, Ctrl-C.
add_executable(sam_learner_tools_tests secured_server_test.cpp)
target_link_libraries(sam_learner_tools_tests PRIVATE sam_training sam_env_service sam_server_harness GTest::gtest_main)
target_compile_definitions(sam_learner_tools_tests PRIVATE SAM_ENV_SERVER_BINARY="$<TARGET_FILE:sam_env_server>"
                           SAM_LEARNER_BINARY="$<TARGET_FILE:sam_learner>" SAM_EVAL_BINARY="$<TARGET_FILE:sam_eval>")
add_dependencies(sam_learner_tools_tests sam_env_server sam_learner sam_eval)
gtest_discover_tests(sam_learner_tools_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_test(NAME learner.command_line
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/command_line_test.py
          --learner $<TARGET_FILE:sam_learner> --eval $<TARGET_FILE:sam_eval>)
set_tests_properties(learner.command_line PROPERTIES TIMEOUT 300)

# Viewer tests: the session and the HTTP API against a real in-process sam_env_server, and the
# page in a real headless Chromium (selenium + chromedriver) against real sam_env_server and
# sam_viewer processes.
if(NOT TARGET sam_viewer_lib)
  return()
endif()
find_package(Torch REQUIRED)  # imported targets are directory-scoped
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The tests' model: a tiny untrained policy, exported by the tests and by its own writer (the
# browser test's sam_viewer --model).
add_library(sam_viewer_tiny_policy STATIC tiny_policy.cpp)
target_link_libraries(sam_viewer_tiny_policy PUBLIC sam_q_networks)
add_executable(sam_viewer_write_tiny_policy write_tiny_policy_main.cpp)
target_link_libraries(sam_viewer_write_tiny_policy PRIVATE sam_viewer_tiny_policy)

add_executable(sam_viewer_tests viewer_session_test.cpp viewer_http_test.cpp)
target_link_libraries(sam_viewer_tests PRIVATE sam_viewer_lib sam_viewer_tiny_policy sam_server_test_support
                      PkgConfig::HTTPLIB GTest::gtest_main)
gtest_discover_tests(sam_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS viewer)

# Skipped (exit 77) only when chromium or chromedriver or python3-selenium is missing.
add_test(NAME viewer.browser
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.py
          --server-binary $<TARGET_FILE:sam_env_server> --viewer-binary $<TARGET_FILE:sam_viewer>
          --policy-writer $<TARGET_FILE:sam_viewer_write_tiny_policy>
          --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser_test.png)
set_tests_properties(viewer.browser PROPERTIES TIMEOUT 120 LABELS viewer SKIP_RETURN_CODE 77)

# Server tests: a real sam.v1 server on loopback with the real simulation, the real
# sam_env_server binary, the Python client against it, and the handler fuzz target.

# The helpers every test of an Environment host uses (a real server on loopback, raw calls);
# the robot bridge's contract tests link it too.
add_library(sam_server_test_support STATIC test_server.cpp)
target_link_libraries(sam_server_test_support PUBLIC sam_env_service sam_env_client sam_server_harness gRPC::grpc++)

add_executable(sam_server_tests
  config_from_proto_test.cpp
  env_config_wire_test.cpp
  env_client_test.cpp
  env_server_concurrency_test.cpp
  env_server_cycle_test.cpp
  env_server_errors_test.cpp
  env_server_hostile_clients_test.cpp
  env_server_limits_test.cpp
  env_server_logging_test.cpp
  env_server_security_test.cpp
  env_server_shutdown_test.cpp
  env_server_standard_services_test.cpp
  instance_registry_test.cpp
  log_rate_limiter_test.cpp
  pinned_worker_pool_test.cpp
  server_process_test.cpp)
target_link_libraries(sam_server_tests PRIVATE sam_server_test_support GTest::gtest_main)
target_compile_definitions(sam_server_tests PRIVATE SAM_ENV_SERVER_BINARY="$<TARGET_FILE:sam_env_server>")
add_dependencies(sam_server_tests sam_env_server)
gtest_discover_tests(sam_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS server)

# Fuzz target for the handlers. With clang and -DSAM_LIBFUZZER=ON it is a libFuzzer binary
# (sam_fuzz_handlers corpus_dir -max_total_time=60); otherwise a deterministic mutation driver.
option(SAM_LIBFUZZER "Build the handler fuzz target with libFuzzer (clang only)" OFF)
if(SAM_LIBFUZZER AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(sam_fuzz_handlers fuzz_handlers.cpp)
  target_compile_options(sam_fuzz_handlers PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(sam_fuzz_handlers PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(sam_fuzz_handlers PRIVATE sam_server_test_support)
  add_test(NAME server.fuzz_handlers COMMAND sam_fuzz_handlers -runs=3000 -seed=1 -max_len=256)
else()
  add_executable(sam_fuzz_handlers fuzz_handlers.cpp fuzz_driver_main.cpp)
  target_link_libraries(sam_fuzz_handlers PRIVATE sam_server_test_support)
  add_test(NAME server.fuzz_handlers COMMAND sam_fuzz_handlers --inputs 3000 --seconds 20 --seed 1)
endif()
set_tests_properties(server.fuzz_handlers PROPERTIES TIMEOUT 120 LABELS server)

# The Python client: a random episode against a real server process.
add_dependencies(sam_server_tests sam_proto_python)
add_test(NAME server.python_client
  COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/scripts/python/test_env_client.py
          --server-binary $<TARGET_FILE:sam_env_server> --stubs ${SAM_PYTHON_GENERATED_DIR})
set_tests_properties(server.python_client PROPERTIES TIMEOUT 120 LABELS server)

# The Python client as a package: installed into a fresh venv (--system-site-packages, pip
# --no-build-isolation --no-deps: no network) and stepping a real server through it.
add_test(NAME server.python_package
  COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/tests/server/python_package_test.py
          --server-binary $<TARGET_FILE:sam_env_server>)
set_tests_properties(server.python_package PROPERTIES TIMEOUT 120 LABELS server)

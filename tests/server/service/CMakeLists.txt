# The service's modules (<module>_test.cpp) and the server's contract tests (env_server_*_test.cpp):
# a real sam.v1 server on loopback with the real simulation, and the real sam_env_server binary.
add_executable(sam_server_service_tests
  access_tokens_test.cpp
  config_from_proto_test.cpp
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
  status_from_exception_test.cpp)
target_link_libraries(sam_server_service_tests PRIVATE sam_server_test_support GTest::gtest_main)
target_compile_definitions(sam_server_service_tests PRIVATE SAM_ENV_SERVER_BINARY="$<TARGET_FILE:sam_env_server>")
add_dependencies(sam_server_service_tests sam_env_server)
gtest_discover_tests(sam_server_service_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS server)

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

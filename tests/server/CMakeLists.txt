# Tests of server/: one folder per part, mirroring server/ (sim, concurrency, client, service,
# harness, tools, pictures, files, cli), and the Python client against a real sam_env_server process.

add_subdirectory(files)
add_subdirectory(cli)

# The helpers every test of an Environment host uses (a real server on loopback, raw calls);
# the robot bridge's and the viewer's tests link it too.
add_library(sam_server_test_support STATIC test_server.cpp)
target_link_libraries(sam_server_test_support PUBLIC sam_env_service sam_env_client sam_server_harness gRPC::grpc++)

add_subdirectory(sim)
add_subdirectory(pictures)
add_subdirectory(concurrency)
add_subdirectory(client)
add_subdirectory(service)
add_subdirectory(harness)
add_subdirectory(tools)

# The Python client: a random episode against a real server process.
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

# SamVectorEnv (many instances over two real server processes: batched steps, auto-reset,
# errors, a lost server) and the observation bounds of SamEnv and SamVectorEnv.
add_test(NAME server.python_vector_env
  COMMAND /usr/bin/python3 ${SAM_SOURCE_ROOT}/tests/server/python_vector_env_test.py
          --server-binary $<TARGET_FILE:sam_env_server> --stubs ${SAM_PYTHON_GENERATED_DIR})
set_tests_properties(server.python_vector_env PROPERTIES TIMEOUT 120 LABELS server)

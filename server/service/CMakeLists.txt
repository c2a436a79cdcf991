# sam_env_service: the sam.v1.Environment service library (the host of instances, the simulation
# instances, what a host's main shares); sam_env_server: its binary;
# sam_bench_grpc: gRPC vs in-process step latency and throughput.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_library(sam_env_service STATIC
  access_tokens.cpp
  config_from_proto.cpp
  env_server.cpp
  environment_service.cpp
  host_main.cpp
  instance_registry.cpp
  log_rate_limiter.cpp
  pinned_worker_pool.cpp
  simulation_instances.cpp
  status_from_exception.cpp
  step_stream_reactor.cpp)
target_include_directories(sam_env_service PUBLIC ${SAM_SOURCE_ROOT})
target_compile_definitions(sam_env_service PRIVATE SAM_VERSION="${PROJECT_VERSION}")
target_link_libraries(sam_env_service
  PUBLIC sam_proto sam_wire sam_rpc_code sam_sim sam_concurrency sam_tls gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog sam_cli
         Threads::Threads)

add_executable(sam_env_server env_server_main.cpp)
target_link_libraries(sam_env_server PRIVATE sam_env_service sam_cli)

add_executable(sam_bench_grpc bench_grpc.cpp)
target_link_libraries(sam_bench_grpc PRIVATE sam_env_service sam_env_client sam_server_harness sam_sim sam_cli spdlog::spdlog)
add_dependencies(sam_bench_grpc sam_env_server)

# sam_rpc_code: the gRPC status codes and their names (client errors and server logs).
# sam_wire: sim structs <-> sam.v1 messages. sam_env_client: the C++ client library.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_library(sam_rpc_code STATIC rpc_code.cpp)
target_include_directories(sam_rpc_code PUBLIC ${SAM_SOURCE_ROOT})

add_library(sam_wire STATIC proto_convert.cpp env_config_wire.cpp)
target_include_directories(sam_wire PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_wire PUBLIC sam_proto sam_sim_config)

add_library(sam_env_client STATIC env_client.cpp)
target_include_directories(sam_env_client PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_env_client PUBLIC sam_rpc_code gRPC::grpc++ sam_sim_config PRIVATE sam_wire sam_proto sam_tls spdlog::spdlog)

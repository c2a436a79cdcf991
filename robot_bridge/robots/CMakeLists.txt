# Robot drivers behind one interface (RobotDriver): the robot config and the Anki Vector over its
# own gRPC API (the simulated robot is the fake world's, in fake_world/).
find_package(yaml-cpp REQUIRED)

# The Vector's API subset (vector_proto/), compiled to messages and gRPC stubs included as
# "vector_external_interface.grpc.pb.h".
set(SAM_VECTOR_PROTO_OUT ${SAM_GENERATED_ROOT}/vector_proto)
file(MAKE_DIRECTORY ${SAM_VECTOR_PROTO_OUT})
add_library(sam_vector_proto STATIC vector_proto/vector_external_interface.proto)
target_include_directories(sam_vector_proto PUBLIC ${SAM_VECTOR_PROTO_OUT})
target_link_libraries(sam_vector_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(sam_vector_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(sam_vector_proto PRIVATE -w)  # generated code
protobuf_generate(TARGET sam_vector_proto LANGUAGE cpp APPEND_PATH PROTOC_OUT_DIR ${SAM_VECTOR_PROTO_OUT})
protobuf_generate(TARGET sam_vector_proto LANGUAGE grpc APPEND_PATH
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  PROTOC_OUT_DIR ${SAM_VECTOR_PROTO_OUT})

add_library(sam_bridge_robots
  drive_failure_streak.cpp
  ini_file.cpp
  robot_config.cpp
  robot_driver.cpp
  vector_driver.cpp
  vector_sdk_config.cpp
)
target_include_directories(sam_bridge_robots PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_robots PUBLIC sam_bridge_config sam_sim yaml-cpp spdlog::spdlog
                                        PRIVATE sam_vector_proto sam_tls)
set_target_properties(sam_bridge_robots PROPERTIES POSITION_INDEPENDENT_CODE ON)

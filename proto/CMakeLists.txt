# The gRPC contract (sam.v1) compiled to C++ messages and service stubs: target sam_proto.
# Generated files land under ${SAM_GENERATED_ROOT}, included as "sam/v1/environment.pb.h".
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(SAM_PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/sam/v1/environment.proto)
set(SAM_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "Import root of the sam protos")
file(MAKE_DIRECTORY ${SAM_GENERATED_ROOT})

add_library(sam_proto STATIC ${SAM_PROTO_FILES})
target_include_directories(sam_proto PUBLIC ${SAM_GENERATED_ROOT})
target_link_libraries(sam_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set_target_properties(sam_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to make -Wextra clean.
target_compile_options(sam_proto PRIVATE -w)

protobuf_generate(TARGET sam_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${SAM_GENERATED_ROOT})
protobuf_generate(TARGET sam_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${SAM_GENERATED_ROOT})

# Python messages and stubs for scripts/python (protoc + grpc_python_plugin, Debian packages).
find_program(SAM_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)  # Debian: protobuf-compiler-grpc
set(SAM_PYTHON_GENERATED_DIR ${SAM_GENERATED_ROOT}/python CACHE INTERNAL "Generated Python stubs")
set(_py_out ${SAM_PYTHON_GENERATED_DIR}/sam/v1/environment_pb2.py
            ${SAM_PYTHON_GENERATED_DIR}/sam/v1/environment_pb2_grpc.py)
add_custom_command(OUTPUT ${_py_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SAM_PYTHON_GENERATED_DIR}
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_SOURCE_DIR}
          --python_out=${SAM_PYTHON_GENERATED_DIR}
          --grpc_python_out=${SAM_PYTHON_GENERATED_DIR}
          --plugin=protoc-gen-grpc_python=${SAM_GRPC_PYTHON_PLUGIN}
          ${SAM_PROTO_FILES}
  DEPENDS ${SAM_PROTO_FILES}
  COMMENT "Generating Python stubs for sam.v1")
add_custom_target(sam_proto_python ALL DEPENDS ${_py_out})

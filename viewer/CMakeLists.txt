# sam_viewer: the browser viewer and click agent. It needs the learner's pieces (the QFunction
# interface, the connection flags, TorchScriptPolicy for --model), so it is built only with
# SAM_BUILD_LEARNER. No translation unit here includes LibTorch: sam_viewer links
# sam_q_networks only for TorchScriptPolicy, whose header is free of torch types.
if(NOT SAM_BUILD_LEARNER OR NOT TARGET sam_q_networks)
  message(STATUS "sam_viewer: skipped (needs SAM_BUILD_LEARNER=ON)")
  return()
endif()

find_package(Torch REQUIRED)  # imported targets are directory-scoped; linked by sam_viewer only
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(sam_viewer_lib STATIC viewer_session.cpp viewer_http.cpp viewer_page.cpp)
target_include_directories(sam_viewer_lib PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_viewer_lib PUBLIC sam_env_client sam_q_networks nlohmann_json::nlohmann_json
                      PRIVATE sam_pictures PkgConfig::HTTPLIB spdlog::spdlog Threads::Threads)

add_executable(sam_viewer sam_viewer_main.cpp)
target_link_libraries(sam_viewer PRIVATE sam_viewer_lib sam_vector_env sam_cli spdlog::spdlog)

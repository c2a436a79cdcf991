# Starting and stopping real host processes (sam_env_server, sam_robot_bridge) for the benchmarks
# and the end-to-end tests; not part of any server or client.
add_library(sam_server_harness STATIC server_process.cpp)
target_include_directories(sam_server_harness PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_server_harness PUBLIC Threads::Threads)

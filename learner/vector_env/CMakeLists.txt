# Environment instances stepped in parallel: in-process threads, or remote servers through
# sam_env_client; and the flags that name the servers.
add_library(sam_vector_env STATIC server_connection.cpp in_process_vector_env.cpp remote_vector_env.cpp)
target_include_directories(sam_vector_env PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_vector_env PUBLIC sam_sim sam_env_client sam_concurrency Threads::Threads spdlog::spdlog)

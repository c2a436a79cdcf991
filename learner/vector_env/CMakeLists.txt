# Environment instances stepped in parallel, one worker thread per slot, over
# sim::EnvironmentInterface: in-process simulations, or remote instances through
# sam_env_client (reconnected when lost); and the flags that name the servers.
add_library(sam_vector_env STATIC server_connection.cpp vector_env.cpp reconnecting_environment.cpp
            in_process_vector_env.cpp remote_vector_env.cpp)
target_include_directories(sam_vector_env PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_vector_env PUBLIC sam_sim sam_env_client sam_concurrency sam_cli Threads::Threads spdlog::spdlog)

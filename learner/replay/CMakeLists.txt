# Experience replay and the rest of a run's resumable state (counters, generators, episodes).
add_library(sam_replay STATIC replay_buffer.cpp training_state.cpp)
target_include_directories(sam_replay PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_replay PUBLIC sam_sim nlohmann_json::nlohmann_json ZLIB::ZLIB)

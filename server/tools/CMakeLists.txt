add_executable(sam_bench_env sam_bench_env.cpp)
target_link_libraries(sam_bench_env PRIVATE sam_sim sam_cli nlohmann_json::nlohmann_json)

add_executable(sam_env_tool sam_env_tool.cpp)
target_link_libraries(sam_env_tool PRIVATE sam_sim sam_pictures sam_cli)

add_executable(sam_fidelity_probe sam_fidelity_probe.cpp)
target_link_libraries(sam_fidelity_probe PRIVATE sam_sim sam_cli nlohmann_json::nlohmann_json)

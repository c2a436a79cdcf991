# sam_bridge_config: the bridge's one config error type (ConfigError) and its one YAML reader
# (YamlFields), shared by the bridge, vision and robot parts.
find_package(yaml-cpp REQUIRED)

add_library(sam_bridge_config STATIC yaml_fields.cpp)
target_include_directories(sam_bridge_config PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_config PUBLIC sam_sim_config yaml-cpp)
set_target_properties(sam_bridge_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

# sam_bridge_config_file: the bridge config file's one reader (LoadBridgeConfig), shared by
# sam_robot_bridge and sam_bridge_tool. A library of its own because it needs the simulation
# (sam_sim: its measured scenes and obstacles), which the vision part, a user of YamlFields, does
# not link; it needs no gRPC.
add_library(sam_bridge_config_file STATIC bridge_config.cpp)
target_include_directories(sam_bridge_config_file PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_config_file PUBLIC sam_bridge_config sam_sim yaml-cpp)
set_target_properties(sam_bridge_config_file PROPERTIES POSITION_INDEPENDENT_CODE ON)

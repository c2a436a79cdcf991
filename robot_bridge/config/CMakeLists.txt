# sam_bridge_config: the bridge's one config error type (ConfigError) and its one YAML reader
# (YamlFields), shared by the bridge, vision and robot parts.
find_package(yaml-cpp REQUIRED)

add_library(sam_bridge_config STATIC yaml_fields.cpp)
target_include_directories(sam_bridge_config PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_config PUBLIC sam_sim_config yaml-cpp)
set_target_properties(sam_bridge_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

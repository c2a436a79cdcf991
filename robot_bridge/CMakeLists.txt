# sam_robot_bridge and its parts; one folder per part.
add_subdirectory(config)
add_subdirectory(bridge)
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(vision)
add_subdirectory(tools)
add_subdirectory(stations)
add_subdirectory(fake_world)

# sam_robot_bridge: the bridge host with the stations' BuiltInStationAssembly().
add_executable(sam_robot_bridge bridge/sam_robot_bridge_main.cpp)
target_link_libraries(sam_robot_bridge PRIVATE sam_bridge sam_bridge_built_in_stations)

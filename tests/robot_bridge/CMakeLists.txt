# Tests of the robot bridge; one folder per part, mirroring robot_bridge/.
add_subdirectory(config)
add_subdirectory(bridge)
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(vision)
add_subdirectory(tools)
add_subdirectory(stations)
add_subdirectory(fake_world)

# Tests of the robot bridge; one folder per part, mirroring robot_bridge/.
add_subdirectory(bridge)

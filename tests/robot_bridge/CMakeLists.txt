# Tests of the robot bridge, one folder per part.
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(vision)
add_subdirectory(tools)

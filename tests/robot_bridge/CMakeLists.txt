# Tests of the robot bridge, one folder per part.
add_subdirectory(robots)
add_subdirectory(control)

# The robot bridge: each part in its own folder.
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(vision)
add_subdirectory(tools)

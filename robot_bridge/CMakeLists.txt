# The robot bridge (issue #7): each part in its own folder.
add_subdirectory(vision)
add_subdirectory(tools)

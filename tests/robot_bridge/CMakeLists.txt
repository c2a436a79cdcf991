# The robot bridge's tests, one folder per part.
add_subdirectory(vision)
add_subdirectory(tools)

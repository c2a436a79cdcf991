# The tests mirror the sources: the tests of server/sim/environment.cpp are in
# tests/server/sim/environment_test.cpp (see tests/README.md). One folder per part of the system;
# each folder registers its own GoogleTest binary.
add_subdirectory(server)
add_subdirectory(learner)
add_subdirectory(viewer)
add_subdirectory(robot_bridge)
add_subdirectory(containers)

# One folder per part of the system; each registers its own GoogleTest binaries.
add_subdirectory(sim)
add_subdirectory(concurrency)
add_subdirectory(server)
add_subdirectory(learner)
add_subdirectory(viewer)
add_subdirectory(robot_bridge)

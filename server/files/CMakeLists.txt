# sam_files: the one way to write a file that must not be lost or seen half-written (temp + fsync +
# rename); the server's pictures, the learner and the robot bridge all link it.
add_library(sam_files atomic_file.cpp)
target_include_directories(sam_files PUBLIC ${SAM_SOURCE_ROOT})
set_target_properties(sam_files PROPERTIES POSITION_INDEPENDENT_CODE ON)

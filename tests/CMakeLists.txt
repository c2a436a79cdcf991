# One folder per part of the system; each registers its own GoogleTest binaries.
foreach(part sim concurrency server learner viewer robot_bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

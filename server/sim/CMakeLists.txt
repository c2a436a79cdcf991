add_library(sam_sim
  actions.cpp
  camera.cpp
  config.cpp
  configuration_space.cpp
  egl_context.cpp
  environment.cpp
  layout.cpp
  local_crop.cpp
  overhead_map.cpp
  path_simplification.cpp
  rewards.cpp
  shortest_path_field.cpp
  state.cpp
  world.cpp
)
target_include_directories(sam_sim PUBLIC ${SAM_SOURCE_ROOT})
target_include_directories(sam_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(sam_sim PRIVATE ${BULLET_LIBRARIES} OpenGL::EGL OpenGL::OpenGL PUBLIC Threads::Threads)
set_target_properties(sam_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# sam_sim_config: the environment's config table and the typed values every config reader
# shares; plain C++ (no Bullet, no EGL), so the wire and the learner's config need nothing else.
add_library(sam_sim_config STATIC config.cpp config_key_listing.cpp config_value.cpp)
target_include_directories(sam_sim_config PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_sim_config PUBLIC nlohmann_json::nlohmann_json)
set_target_properties(sam_sim_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(sam_sim
  actions.cpp
  camera.cpp
  configuration_space.cpp
  egl_context.cpp
  environment.cpp
  explicit_scene.cpp
  layout.cpp
  local_crop.cpp
  overhead_map.cpp
  path_simplification.cpp
  physics/contact_islands.cpp
  physics/drive_constraint.cpp
  physics/multibody_contact_rows.cpp
  physics/multibody_row_solver.cpp
  physics/rigid_multibody_response.cpp
  rewards.cpp
  step_bookkeeping.cpp
  shortest_path_field.cpp
  state.cpp
  world.cpp
)
target_include_directories(sam_sim PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_sim PRIVATE PkgConfig::BULLET_FLOAT64 nlohmann_json::nlohmann_json OpenGL::EGL OpenGL::OpenGL
                      PUBLIC sam_sim_config Threads::Threads)
set_target_properties(sam_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The solver's row loops (a row's dot products and impulse updates over 6 + dofs entries) vectorize
# at -O3 and not at the build's -O2, whose cost model refuses loops that need a check of their trip
# count or of aliasing; the dot products' sums keep their order (in-order reductions), so the bits
# are the same (every golden hash holds). 7-8% less CPU for the same recorded actions
# (docs/BENCHMARKS.md, compare_builds.py).
set_source_files_properties(physics/multibody_row_solver.cpp PROPERTIES COMPILE_OPTIONS "-O3")

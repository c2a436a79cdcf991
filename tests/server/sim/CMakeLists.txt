# The simulation's modules, one <module>_test.cpp each (physics/ for server/sim/physics/), in one
# binary linked against the simulation library.
add_executable(sam_server_sim_tests
  actions_test.cpp
  camera_test.cpp
  config_key_listing_test.cpp
  config_table_test.cpp
  config_test.cpp
  configuration_space_test.cpp
  environment_golden_test.cpp
  environment_test.cpp
  explicit_scene_test.cpp
  grid_test.cpp
  layout_test.cpp
  local_crop_test.cpp
  overhead_map_test.cpp
  path_simplification_test.cpp
  physics/bullet_version_test.cpp
  physics/contact_islands_test.cpp
  physics/drive_constraint_test.cpp
  physics/multibody_row_solver_test.cpp
  physics/rigid_multibody_response_test.cpp
  rewards_test.cpp
  shortest_path_field_test.cpp
  state_test.cpp
  step_bookkeeping_test.cpp
  text_values_test.cpp
  world_against_bullet_test.cpp
  world_test.cpp)
target_include_directories(sam_server_sim_tests PRIVATE ${SAM_SOURCE_ROOT})
target_link_libraries(sam_server_sim_tests PRIVATE sam_sim sam_pictures PkgConfig::BULLET_FLOAT64 GTest::gtest GTest::gtest_main)
gtest_discover_tests(sam_server_sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)

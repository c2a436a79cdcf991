# sam_bridge_stations: the stations sam_robot_bridge runs (Reset/Step against the mirror from
# tracked poses, the real station's devices, the --fake-world station) and BuiltInStationAssembly().
add_library(sam_bridge_stations
  built_in_stations.cpp
  camera_station_devices.cpp
  fake_world.cpp
  mirror_table.cpp
  physics_plant.cpp
  stillness_watch.cpp
  tracked_station.cpp
)
target_include_directories(sam_bridge_stations PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_stations PUBLIC sam_bridge sam_bridge_vision sam_bridge_control sam_bridge_robots sam_sim
                                          spdlog::spdlog)

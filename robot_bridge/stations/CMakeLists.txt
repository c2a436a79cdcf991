# sam_bridge_stations: what a station runs (Reset/Step against the mirror from tracked poses) and
# the real station's hardware.
add_library(sam_bridge_stations
  camera_station_hardware.cpp
  mirror_table.cpp
  stillness_watch.cpp
  tracked_station.cpp
)
target_include_directories(sam_bridge_stations PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_stations PUBLIC sam_bridge sam_bridge_vision sam_bridge_control sam_bridge_robots sam_sim
                                          spdlog::spdlog)

# sam_bridge_built_in_stations: the stations sam_robot_bridge is built with, a real one or the
# --fake-world's, and BuiltInStationAssembly().
add_library(sam_bridge_built_in_stations built_in_stations.cpp)
target_include_directories(sam_bridge_built_in_stations PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_built_in_stations PUBLIC sam_bridge_stations sam_bridge_fake_world spdlog::spdlog)

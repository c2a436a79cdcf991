# sam_bridge: the host side of sam_robot_bridge: clock, station pool, bridge instances and their
# factory, and what its main() does; the bridge config it serves is read by sam_bridge_config_file
# (config/). The stations' parts (vision, robots, episode logic) come in through Station and
# BuiltInStationAssembly().
find_package(yaml-cpp REQUIRED)

add_library(sam_bridge STATIC
  bridge_instance.cpp
  bridge_instance_factory.cpp
  clock.cpp
  robot_bridge_host.cpp
  station_pool.cpp
  stop_signal.cpp)
target_include_directories(sam_bridge PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge PUBLIC sam_bridge_config_file sam_env_service sam_sim yaml-cpp spdlog::spdlog CLI11::CLI11)

# Robot drivers behind one interface (RobotDriver): the robot config, a simulated
# differential-drive robot and the Anki Vector over its own gRPC API.
find_package(yaml-cpp REQUIRED)

add_library(sam_bridge_robots
  robot_config.cpp
  robot_driver.cpp
)
target_include_directories(sam_bridge_robots PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_robots PUBLIC sam_sim yaml-cpp spdlog::spdlog)
set_target_properties(sam_bridge_robots PROPERTIES POSITION_INDEPENDENT_CODE ON)

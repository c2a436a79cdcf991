# sam_bridge_fake_world: the stand-ins for a real station that sam_robot_bridge --fake-world and
# the tests run on: a second simulation of the room (FakeWorld), a synthetic overhead camera that
# renders its tags with lens distortion, and a simulated differential-drive robot with its plants
# (kinematic, or the simulation's robot under physics).
add_library(sam_bridge_fake_world
  distorted_camera_renderer.cpp
  fake_world.cpp
  kinematic_plant.cpp
  physics_plant.cpp
  simulated_diff_drive_robot.cpp
  synthetic_station.cpp
  synthetic_tabletop_camera.cpp
)
target_include_directories(sam_bridge_fake_world PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_fake_world PUBLIC sam_bridge_stations sam_bridge_vision sam_bridge_robots sam_bridge
                                            sam_sim spdlog::spdlog)

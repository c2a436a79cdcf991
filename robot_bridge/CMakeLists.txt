# sam_robot_bridge and its parts; one folder per part.
add_subdirectory(bridge)
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(vision)
add_subdirectory(tools)
add_subdirectory(stations)

# sam_robot_bridge is sam_bridge plus a library defining BuiltInStationAssembly() from the
# stations' parts; it is built once that library (sam_bridge_stations, added above) exists.
if(TARGET sam_bridge_stations)
  add_executable(sam_robot_bridge bridge/sam_robot_bridge_main.cpp)
  target_link_libraries(sam_robot_bridge PRIVATE sam_bridge sam_bridge_stations)
else()
  # Until then its main is compiled (not linked), so it stays correct.
  add_library(sam_robot_bridge_main_compiles OBJECT bridge/sam_robot_bridge_main.cpp)
  target_link_libraries(sam_robot_bridge_main_compiles PRIVATE sam_bridge)
endif()

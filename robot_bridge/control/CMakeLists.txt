# The closed-loop waypoint controller: tracked poses in, wheel speeds out.
add_library(sam_bridge_control waypoint_controller.cpp)
target_include_directories(sam_bridge_control PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_control PUBLIC sam_bridge_robots)
set_target_properties(sam_bridge_control PROPERTIES POSITION_INDEPENDENT_CODE ON)

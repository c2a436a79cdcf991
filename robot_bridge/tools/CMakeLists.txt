# sam_bridge_tool and the pieces it is made of: tag sheets, print files, detection JSON, and what
# `track` takes from one station of a bridge config (read by LoadBridgeConfig,
# sam_bridge_config_file).
find_package(ZLIB REQUIRED)

add_library(sam_bridge_tools
  detections_json.cpp
  print_files.cpp
  station_vision.cpp
  tag_sheet.cpp
)
target_include_directories(sam_bridge_tools PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_tools PUBLIC sam_bridge_config_file sam_bridge_vision sam_sim nlohmann_json::nlohmann_json
                                       PRIVATE ZLIB::ZLIB)

add_executable(sam_bridge_tool sam_bridge_tool.cpp)
target_link_libraries(sam_bridge_tool PRIVATE sam_bridge_tools sam_pictures sam_files sam_cli)

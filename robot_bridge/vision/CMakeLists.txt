# Camera sources, calibration, AprilTag detection, the room frame from floor tags and the scene
# tracker (the synthetic camera that renders the fake world is in fake_world/).
find_package(apriltag REQUIRED)
find_package(yaml-cpp REQUIRED)
# aruco (ChArUco boards) comes from opencv_contrib: Debian's libopencv-contrib-dev.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)

add_library(sam_bridge_vision
  apriltag_detector.cpp
  camera_calibration.cpp
  camera_config.cpp
  camera_intrinsics.cpp
  camera_pose.cpp
  camera_source.cpp
  corner_tag_average.cpp
  lens_undistortion.cpp
  pose_filter.cpp
  room_frame.cpp
  scene_tracker.cpp
  tag_family.cpp
  tag_layout.cpp
  tracker_config.cpp
  tracking_view.cpp
)
target_include_directories(sam_bridge_vision PUBLIC ${SAM_SOURCE_ROOT})
target_link_libraries(sam_bridge_vision
  PUBLIC sam_bridge_config opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d yaml-cpp
         Eigen3::Eigen
  PRIVATE apriltag::apriltag opencv_aruco sam_files)
set_target_properties(sam_bridge_vision PROPERTIES POSITION_INDEPENDENT_CODE ON)

// A real station's folder for `sam_robot_bridge --config`, for the process tests: the Vector's
// certificate and its sdk_config.ini entry (the robot is a fake gateway on loopback), the camera's
// calibration, the tag layout, a recorded camera (a folder of numbered PNG frames) and the bridge
// config naming them.
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "robot_bridge/vision/camera_intrinsics.h"

namespace sam::testing {

// Every member has an initializer, so that designated initializers may leave any out.
struct VectorStationFiles {
  std::string robot_name = {};  // the sdk_config.ini entry's name, as the certificate names the robot
  std::string guid = {};
  std::string cert_pem = {};
  int gateway_port = 0;
  bridge::CameraIntrinsics intrinsics = {};  // camera.yaml
  std::string tags_yaml = {};                // tags.yaml, the tag layout
  // The recording: frame k (k < frame_count) is frames[k % frames.size()]; repeats are hard
  // links to its first file (copies where the file system has none), so a long recording of a
  // still table is one image on disk.
  std::vector<cv::Mat> frames = {};
  int frame_count = 1;
  std::string timing_yaml = {};  // the station's timing section as a YAML flow map; "" for the defaults
};

class VectorStationFolder {
 public:
  // Writes the folder under $TMPDIR (or /tmp), named after `name` and this process's id.
  VectorStationFolder(const std::string& name, const VectorStationFiles& files);
  ~VectorStationFolder();  // removes it
  VectorStationFolder(const VectorStationFolder&) = delete;
  VectorStationFolder& operator=(const VectorStationFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path config() const { return dir_ / "bridge.yaml"; }

 private:
  std::filesystem::path dir_;
};

}  // namespace sam::testing

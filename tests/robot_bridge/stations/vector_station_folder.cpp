#include "tests/robot_bridge/stations/vector_station_folder.h"

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace sam::testing {
namespace {

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

std::string FrameName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05d.png", index);
  return name;
}

}  // namespace

VectorStationFolder::VectorStationFolder(const std::string& name, const VectorStationFiles& files) {
  const char* tmp = std::getenv("TMPDIR");
  dir_ = std::filesystem::path(tmp ? tmp : "/tmp") / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_ / "frames");
  const std::string cert_file = files.robot_name + "-00e2b007.cert";
  WriteFile(dir_ / cert_file, files.cert_pem);
  WriteFile(dir_ / "sdk_config.ini", "[00e2b007]\ncert = " + cert_file + "\nip = 127.0.0.1\nname = " +
                                         files.robot_name + "\nguid = " + files.guid + "\n");
  bridge::SaveCameraIntrinsics(dir_ / "camera.yaml", files.intrinsics);
  WriteFile(dir_ / "tags.yaml", files.tags_yaml);
  if (files.frames.empty()) throw std::invalid_argument("VectorStationFolder: no frames to record");
  for (int k = 0; k < files.frame_count; ++k) {
    const std::filesystem::path frame = dir_ / "frames" / FrameName(k);
    const int image = k % static_cast<int>(files.frames.size());
    if (k == image) {
      if (!cv::imwrite(frame.string(), files.frames[image])) throw std::runtime_error("cannot write " + frame.string());
    } else {
      std::error_code no_link;  // a file system without hard links gets copies
      std::filesystem::create_hard_link(dir_ / "frames" / FrameName(image), frame, no_link);
      if (no_link) std::filesystem::copy_file(dir_ / "frames" / FrameName(image), frame);
    }
  }
  WriteFile(dir_ / "bridge.yaml",
            "stations:\n"
            "  - name: table-1\n"
            "    room: SmallEmpty\n"
            "    camera: {source: frames, calibration: camera.yaml, frames_per_s: 30}\n"
            "    tags: tags.yaml\n"
            "    robot: {driver: vector, name: " +
                files.robot_name + ", sdk_config: sdk_config.ini, port: " + std::to_string(files.gateway_port) + "}\n" +
                (files.timing_yaml.empty() ? "" : "    timing: " + files.timing_yaml + "\n"));
}

VectorStationFolder::~VectorStationFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

}  // namespace sam::testing

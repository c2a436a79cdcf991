// One robot's entry of the Vector SDK's sdk_config.ini (written by `python3 -m
// anki_vector.configure`): a section per robot serial with its cert file, ip, name and guid.
#pragma once

#include <filesystem>
#include <string>

namespace sam::bridge {

struct VectorSdkEntry {
  std::string serial;               // the section name
  std::string name;                 // "Vector-A1B2": the TLS name of the robot's certificate
  std::string ip;                   // the robot's address on the local network
  std::filesystem::path cert_path;  // the robot's certificate (PEM), as the SDK downloaded it
  std::string guid;                 // the client token: "authorization: Bearer <guid>"
};

// The entry whose name is `robot_name` (exactly, else ignoring case, as the SDK matches), or whose
// serial is `robot_name`. A relative cert path is relative to the ini file's folder. Throws
// ConfigError naming the file, the name and the robots it lists, or the missing field.
VectorSdkEntry LoadVectorSdkEntry(const std::filesystem::path& sdk_config_path, const std::string& robot_name);

}  // namespace sam::bridge

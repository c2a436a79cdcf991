#include "robot_bridge/robots/vector_sdk_config.h"

#include <strings.h>

#include <vector>

#include "robot_bridge/config/config_error.h"
#include "robot_bridge/robots/ini_file.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

namespace {

bool EqualIgnoringCase(const std::string& a, const std::string& b) { return strcasecmp(a.c_str(), b.c_str()) == 0; }

const IniSections::value_type* FindRobot(const IniSections& sections, const std::string& robot_name) {
  for (const auto& section : sections) {
    const auto name = section.second.find("name");
    if (name != section.second.end() && name->second == robot_name) return &section;
  }
  for (const auto& section : sections) {
    const auto name = section.second.find("name");
    if (EqualIgnoringCase(section.first, robot_name) ||
        (name != section.second.end() && EqualIgnoringCase(name->second, robot_name))) {
      return &section;
    }
  }
  return nullptr;
}

}  // namespace

VectorSdkEntry LoadVectorSdkEntry(const std::filesystem::path& sdk_config_path, const std::string& robot_name) {
  const IniSections sections = ReadIniFile(sdk_config_path);
  const IniSections::value_type* robot = FindRobot(sections, robot_name);
  if (robot == nullptr) {
    std::vector<std::string> robots;
    for (const auto& [serial, fields] : sections) {
      const auto name = fields.find("name");
      robots.push_back((name == fields.end() ? "(no name)" : name->second) + " [" + serial + "]");
    }
    throw ConfigError(sdk_config_path.string() + " has no robot named '" + sim::ExcerptForMessage(robot_name) +
                      "'; it lists: " + (robots.empty() ? "none" : sim::JoinNames(robots)) +
                      " (run `python3 -m anki_vector.configure` to add one)");
  }
  const auto field = [&](const std::string& key) {
    const auto found = robot->second.find(key);
    if (found == robot->second.end() || found->second.empty()) {
      throw ConfigError(sdk_config_path.string() + " [" + robot->first + "] has no '" + key +
                        "'; each robot needs cert, ip, name and guid");
    }
    return found->second;
  };
  VectorSdkEntry entry;
  entry.serial = robot->first;
  entry.name = field("name");
  entry.ip = field("ip");
  entry.guid = field("guid");
  entry.cert_path = field("cert");
  if (entry.cert_path.is_relative()) entry.cert_path = sdk_config_path.parent_path() / entry.cert_path;
  return entry;
}

}  // namespace sam::bridge

#include "server/sim/explicit_scene.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "server/sim/text_values.h"

namespace sam::sim {
namespace {

using Json = nlohmann::json;

constexpr double kMaxObstacleSide_m = 2 * kMaxRoomSide_m + 4.0;  // walls reach past the room

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ConfigError("explicit scene: " + where + ": " + what);
}

double Number(const Json& object, const std::string& where, const char* key) {
  if (!object.contains(key)) Fail(where, std::string("missing \"") + key + "\"");
  const Json& value = object.at(key);
  if (!value.is_number()) Fail(where + "." + key, "must be a number, not " + ExcerptForMessage(value.dump()));
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(where + "." + key, "must be finite");
  return number;
}

Pose2 PoseOf(const Json& object, const std::string& where) {
  if (!object.is_object()) Fail(where, "must be an object with x_m, y_m and heading_rad");
  return Pose2{Number(object, where, "x_m"), Number(object, where, "y_m"), Number(object, where, "heading_rad")};
}

const Json& ArrayOf(const Json& root, const char* key) {
  if (!root.contains(key)) Fail(key, "missing (an array, possibly empty)");
  const Json& value = root.at(key);
  if (!value.is_array()) Fail(key, "must be an array");
  return value;
}

void RequireInsideRoom(const Pose2& pose, double length_m, double width_m, const std::string& where) {
  if (std::abs(pose.x_m) > length_m / 2 || std::abs(pose.y_m) > width_m / 2) {
    std::ostringstream message;
    message << "(" << pose.x_m << ", " << pose.y_m << ") lies outside the room, |x| <= " << length_m / 2
            << " and |y| <= " << width_m / 2;
    Fail(where, message.str());
  }
}

}  // namespace

ExplicitScene ParseExplicitScene(std::string_view json_text) {
  Json root;
  try {
    root = Json::parse(json_text);
  } catch (const Json::parse_error& error) {
    Fail("text", std::string("is not JSON (") + error.what() + ")");
  }
  if (!root.is_object()) Fail("text", "must be a JSON object");
  ExplicitScene scene;
  scene.room_length_m = Number(root, "scene", "room_length_m");
  scene.room_width_m = Number(root, "scene", "room_width_m");
  for (const char* key : {"room_length_m", "room_width_m"}) {
    const double side = root.at(key).get<double>();
    if (side <= 0 || side > kMaxRoomSide_m) {
      Fail(key, FormatDoubleText(side) + " is outside (0, " + FormatDoubleText(kMaxRoomSide_m) + "]");
    }
  }
  const Json& obstacles = ArrayOf(root, "obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    const Json& item = obstacles[i];
    if (!item.is_object() || !item.contains("kind") || !item.at("kind").is_string()) {
      Fail(where, "must be an object with \"kind\": \"box\" or \"corner\"");
    }
    Obstacle obstacle;
    obstacle.pose = PoseOf(item, where);
    const std::string kind = item.at("kind").get<std::string>();
    if (kind == "box") {
      obstacle.kind = ObstacleKind::kColumn;
      obstacle.length_m = Number(item, where, "length_m");
      obstacle.width_m = Number(item, where, "width_m");
      for (double side : {obstacle.length_m, obstacle.width_m}) {
        if (side <= 0 || side > kMaxObstacleSide_m) {
          Fail(where, "a box side of " + FormatDoubleText(side) + " m is outside (0, " +
                          FormatDoubleText(kMaxObstacleSide_m) + "]");
        }
      }
    } else if (kind == "corner") {
      obstacle.kind = ObstacleKind::kCornerFillet;
    } else {
      Fail(where + ".kind", ExcerptForMessage(kind) + " is not a kind; use \"box\" or \"corner\"");
    }
    scene.obstacles.push_back(obstacle);
  }
  if (!root.contains("robot")) Fail("robot", "missing");
  scene.robot = PoseOf(root.at("robot"), "robot");
  const Json& cubes = ArrayOf(root, "cubes");
  const int max_cubes = MaxCubesForRoom(scene.room_length_m, scene.room_width_m);
  if (static_cast<int>(cubes.size()) > max_cubes) {
    Fail("cubes", std::to_string(cubes.size()) + " cubes; this room holds at most " + std::to_string(max_cubes));
  }
  for (std::size_t i = 0; i < cubes.size(); ++i)
    scene.cubes.push_back(PoseOf(cubes[i], "cubes[" + std::to_string(i) + "]"));
  return scene;
}

ExplicitScene LoadExplicitScene(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError("explicit scene: cannot read " + path);
  std::ostringstream text;
  text << file.rdbuf();
  try {
    return ParseExplicitScene(text.str());
  } catch (const ConfigError& error) {
    throw ConfigError(path + ": " + error.what());
  }
}

std::string ExplicitSceneToJson(const ExplicitScene& scene) {
  auto pose = [](const Pose2& p) { return Json{{"x_m", p.x_m}, {"y_m", p.y_m}, {"heading_rad", p.heading_rad}}; };
  Json obstacles = Json::array();
  for (const Obstacle& obstacle : scene.obstacles) {
    Json item = pose(obstacle.pose);
    if (obstacle.kind == ObstacleKind::kCornerFillet) {
      item["kind"] = "corner";
    } else {
      item["kind"] = "box";
      item["length_m"] = obstacle.length_m;
      item["width_m"] = obstacle.width_m;
    }
    obstacles.push_back(item);
  }
  Json cubes = Json::array();
  for (const Pose2& cube : scene.cubes) cubes.push_back(pose(cube));
  return Json{{"room_length_m", scene.room_length_m},
              {"room_width_m", scene.room_width_m},
              {"obstacles", obstacles},
              {"robot", pose(scene.robot)},
              {"cubes", cubes}}
      .dump();
}

RoomLayout LayoutFromScene(const ExplicitScene& scene, const EnvConfig& config) {
  if (scene.room_length_m != config.room_length || scene.room_width_m != config.room_width) {
    Fail("room", FormatDoubleText(scene.room_length_m) + " x " + FormatDoubleText(scene.room_width_m) +
                     " m is not the environment's room, " + FormatDoubleText(config.room_length) + " x " +
                     FormatDoubleText(config.room_width) + " m");
  }
  RequireInsideRoom(scene.robot, scene.room_length_m, scene.room_width_m, "robot");
  for (std::size_t i = 0; i < scene.cubes.size(); ++i) {
    RequireInsideRoom(scene.cubes[i], scene.room_length_m, scene.room_width_m, "cubes[" + std::to_string(i) + "]");
  }
  RoomLayout layout;
  layout.room_length_m = scene.room_length_m;
  layout.room_width_m = scene.room_width_m;
  layout.receptacle_center_m = ReceptacleCenter(scene.room_length_m, scene.room_width_m);
  layout.obstacles = scene.obstacles;
  layout.robot_start = scene.robot;
  layout.cube_starts = scene.cubes;
  return layout;
}

}  // namespace sam::sim

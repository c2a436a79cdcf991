#include "server/client/proto_convert.h"

#include <bit>
#include <cstring>
#include <stdexcept>

namespace sam::wire {

static_assert(std::endian::native == std::endian::little,
              "observation bytes are float32 little-endian; add a byte swap for this platform");
static_assert(sizeof(float) == 4);

void ObservationToProto(const sim::Observation& observation, v1::Observation* out) {
  out->set_channels(static_cast<std::uint32_t>(observation.channels));
  out->set_height(static_cast<std::uint32_t>(observation.height));
  out->set_width(static_cast<std::uint32_t>(observation.width));
  out->set_data(reinterpret_cast<const char*>(observation.data.data()), observation.data.size() * sizeof(float));
}

void ObservationFromProto(const v1::Observation& proto, sim::Observation& out) {
  // Bounded first, so that the product below cannot wrap round for absurd shapes.
  constexpr std::uint32_t kMaxDimension = 1u << 16;
  if (proto.channels() > kMaxDimension || proto.height() > kMaxDimension || proto.width() > kMaxDimension) {
    throw std::invalid_argument("observation shape [" + std::to_string(proto.channels()) + ", " +
                                std::to_string(proto.height()) + ", " + std::to_string(proto.width()) +
                                "] has a dimension above " + std::to_string(kMaxDimension));
  }
  const std::size_t expected_bytes =
      static_cast<std::size_t>(proto.channels()) * proto.height() * proto.width() * sizeof(float);
  if (proto.data().size() != expected_bytes) {
    throw std::invalid_argument("observation data has " + std::to_string(proto.data().size()) + " bytes; shape [" +
                                std::to_string(proto.channels()) + ", " + std::to_string(proto.height()) + ", " +
                                std::to_string(proto.width()) + "] needs " + std::to_string(expected_bytes));
  }
  out.channels = static_cast<int>(proto.channels());
  out.height = static_cast<int>(proto.height());
  out.width = static_cast<int>(proto.width());
  out.data.resize(expected_bytes / sizeof(float));
  if (expected_bytes > 0) std::memcpy(out.data.data(), proto.data().data(), expected_bytes);
}

void SpecToProto(const sim::EnvSpec& spec, v1::EnvSpec* out) {
  out->clear_observation_shape();
  out->add_observation_shape(static_cast<std::uint32_t>(spec.channels));
  out->add_observation_shape(static_cast<std::uint32_t>(spec.height));
  out->add_observation_shape(static_cast<std::uint32_t>(spec.width));
  out->clear_channel_names();
  for (const std::string& name : spec.channel_names) out->add_channel_names(name);
  out->set_num_actions(static_cast<std::uint32_t>(spec.num_actions));
  out->set_action_kind(spec.action_kind == sim::ActionKind::kSteeringCommands ? v1::ACTION_KIND_STEERING_COMMANDS
                                                                              : v1::ACTION_KIND_SPATIAL_MAP);
}

sim::EnvSpec SpecFromProto(const v1::EnvSpec& proto) {
  if (proto.observation_shape_size() != 3) {
    throw std::invalid_argument("env spec observation_shape has " + std::to_string(proto.observation_shape_size()) +
                                " dimensions; expected 3 ([C, H, W])");
  }
  sim::EnvSpec spec;
  spec.channels = static_cast<int>(proto.observation_shape(0));
  spec.height = static_cast<int>(proto.observation_shape(1));
  spec.width = static_cast<int>(proto.observation_shape(2));
  spec.channel_names.assign(proto.channel_names().begin(), proto.channel_names().end());
  spec.num_actions = static_cast<int>(proto.num_actions());
  spec.action_kind = proto.action_kind() == v1::ACTION_KIND_STEERING_COMMANDS ? sim::ActionKind::kSteeringCommands
                                                                              : sim::ActionKind::kSpatialMap;
  return spec;
}

void StepInfoToProto(const sim::StepInfo& info, v1::StepInfo* out) {
  out->set_ministeps(info.ministeps);
  out->set_distance(info.distance_m);
  out->set_cubes(info.cubes);
  out->set_cumulative_cubes(info.cumulative_cubes);
  out->set_cumulative_distance(info.cumulative_distance_m);
  out->set_cumulative_reward(info.cumulative_reward);
  out->set_collision(info.collision);
  out->set_inactivity(info.inactivity);
  out->set_cubes_out_of_play(info.cubes_out_of_play);
  out->set_nonmovement(info.nonmovement);
  out->set_physics_steps(info.physics_steps);
  out->set_steps(info.steps);
}

void StepResultToProto(const sim::StepResult& result, v1::StepResponse* out) {
  ObservationToProto(result.observation, out->mutable_observation());
  out->set_reward(result.info.reward);
  out->set_done(result.info.done);
  out->set_truncated(result.info.truncated);
  StepInfoToProto(result.info, out->mutable_info());
}

void StepResultFromProto(const v1::StepResponse& proto, sim::StepResult& out) {
  ObservationFromProto(proto.observation(), out.observation);
  sim::StepInfo& info = out.info;
  const v1::StepInfo& wire = proto.info();
  info.reward = proto.reward();
  info.done = proto.done();
  info.truncated = proto.truncated();
  info.ministeps = wire.ministeps();
  info.distance_m = wire.distance();
  info.cubes = wire.cubes();
  info.cubes_out_of_play = wire.cubes_out_of_play();
  info.cumulative_cubes = wire.cumulative_cubes();
  info.cumulative_distance_m = wire.cumulative_distance();
  info.cumulative_reward = wire.cumulative_reward();
  info.collision = wire.collision();
  info.nonmovement = wire.nonmovement();
  info.inactivity = wire.inactivity();
  info.physics_steps = wire.physics_steps();
  info.steps = wire.steps();
}

namespace {

void PoseToProto(const sim::Pose2& pose, v1::Pose2D* out) {
  out->set_x(pose.x_m);
  out->set_y(pose.y_m);
  out->set_heading(pose.heading_rad);
}

sim::Pose2 PoseFromProto(const v1::Pose2D& proto) { return sim::Pose2{proto.x(), proto.y(), proto.heading()}; }

}  // namespace

void SceneToProto(const sim::SceneSnapshot& scene, v1::GetSceneResponse* out) {
  out->set_room_length(scene.room_length_m);
  out->set_room_width(scene.room_width_m);
  out->mutable_receptacle_center()->set_x(scene.receptacle_center_m.x_m);
  out->mutable_receptacle_center()->set_y(scene.receptacle_center_m.y_m);
  out->set_receptacle_width(scene.receptacle_width_m);
  PoseToProto(scene.robot, out->mutable_robot());
  for (const sim::CubeState& cube : scene.cubes) {
    v1::SceneCube* proto = out->add_cubes();
    PoseToProto(cube.pose, proto->mutable_pose());
    proto->set_z(cube.z_m);
    proto->set_removed(cube.removed);
  }
  for (const sim::ObstacleFootprint& obstacle : scene.obstacles) {
    v1::SceneObstacle* proto = out->add_obstacles();
    for (const sim::Vec2& point : obstacle.polygon_m) {
      v1::Point2D* corner = proto->add_outline();
      corner->set_x(point.x_m);
      corner->set_y(point.y_m);
    }
  }
}

sim::SceneSnapshot SceneFromProto(const v1::GetSceneResponse& proto) {
  sim::SceneSnapshot scene;
  scene.room_length_m = proto.room_length();
  scene.room_width_m = proto.room_width();
  scene.receptacle_center_m = sim::Vec2{proto.receptacle_center().x(), proto.receptacle_center().y()};
  scene.receptacle_width_m = proto.receptacle_width();
  scene.robot = PoseFromProto(proto.robot());
  for (const v1::SceneCube& cube : proto.cubes()) {
    scene.cubes.push_back(sim::CubeState{PoseFromProto(cube.pose()), cube.z(), cube.removed()});
  }
  for (const v1::SceneObstacle& obstacle : proto.obstacles()) {
    sim::ObstacleFootprint footprint;
    for (const v1::Point2D& point : obstacle.outline()) footprint.polygon_m.push_back(sim::Vec2{point.x(), point.y()});
    scene.obstacles.push_back(std::move(footprint));
  }
  return scene;
}

}  // namespace sam::wire

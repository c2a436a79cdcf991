// The sim structs <-> sam.v1 messages, every field both ways: distinct values in every field so
// that a swapped or dropped one shows, and the edge values (infinities, NaN, extremes, empty).
#include "server/client/proto_convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace sam::wire {
namespace {

using Limits = std::numeric_limits<double>;
using IntLimits = std::numeric_limits<int>;

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

sim::Observation EdgeValuedObservation() {
  sim::Observation observation;
  observation.channels = 2;
  observation.height = 3;
  observation.width = 4;
  for (int k = 0; k < 24; ++k) observation.data.push_back(0.125f * static_cast<float>(k) - 1.0f);
  observation.data[1] = -0.0f;
  observation.data[2] = std::numeric_limits<float>::infinity();
  observation.data[3] = -std::numeric_limits<float>::infinity();
  observation.data[4] = std::numeric_limits<float>::quiet_NaN();
  observation.data[5] = std::numeric_limits<float>::denorm_min();
  observation.data[6] = std::numeric_limits<float>::max();
  observation.data[7] = std::numeric_limits<float>::lowest();
  return observation;
}

TEST(ProtoConvert, ObservationsTravelAsLittleEndianFloat32BytesInChwOrder) {
  const sim::Observation observation = EdgeValuedObservation();
  v1::Observation proto;
  ObservationToProto(observation, &proto);
  EXPECT_EQ(proto.channels(), 2u);
  EXPECT_EQ(proto.height(), 3u);
  EXPECT_EQ(proto.width(), 4u);
  ASSERT_EQ(proto.data().size(), 2u * 3 * 4 * 4);
  // Element (c=1, h=2, w=3) is the last one; 2.0f is 0x40000000.
  const unsigned char two[4] = {0x00, 0x00, 0x00, 0x40};
  sim::Observation with_two = observation;
  with_two.data.back() = 2.0f;
  ObservationToProto(with_two, &proto);
  EXPECT_EQ(std::memcmp(proto.data().data() + 23 * 4, two, 4), 0);

  sim::Observation back;
  ObservationFromProto(proto, back);
  EXPECT_EQ(back.channels, 2);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.width, 4);
  ASSERT_EQ(back.data.size(), with_two.data.size());
  for (std::size_t k = 0; k < back.data.size(); ++k) {
    EXPECT_TRUE(SameBits(back.data[k], with_two.data[k])) << "element " << k;  // -0 and NaN included
  }
}

TEST(ProtoConvert, AnEmptyObservationRoundTrips) {
  v1::Observation proto;
  ObservationToProto(sim::Observation{}, &proto);
  EXPECT_TRUE(proto.data().empty());
  sim::Observation back;
  ObservationFromProto(proto, back);
  EXPECT_EQ(back.channels, 0);
  EXPECT_TRUE(back.data.empty());
}

TEST(ProtoConvert, AnAbsurdShapeIsRefusedBeforeItsSizeCanWrapRound) {
  v1::Observation proto;
  // 2^22 * 2^21 * 2^21 floats is 2^66 bytes: 0 in 64 bits, which the empty data would match.
  proto.set_channels(1u << 22);
  proto.set_height(1u << 21);
  proto.set_width(1u << 21);
  sim::Observation out;
  try {
    ObservationFromProto(proto, out);
    FAIL() << "a shape of 2^64 floats was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("[4194304, 2097152, 2097152] has a dimension above 65536"),
              std::string::npos)
        << error.what();
  }
}

TEST(ProtoConvert, ObservationBytesThatDoNotFitTheShapeAreRefusedNamingBoth) {
  v1::Observation proto;
  proto.set_channels(1);
  proto.set_height(2);
  proto.set_width(2);
  proto.set_data(std::string(7, '\0'));
  sim::Observation out;
  out.data = {1.0f};
  try {
    ObservationFromProto(proto, out);
    FAIL() << "7 bytes for a [1, 2, 2] observation were accepted";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("7 bytes"), std::string::npos) << message;
    EXPECT_NE(message.find("[1, 2, 2]"), std::string::npos) << message;
    EXPECT_NE(message.find("needs 16"), std::string::npos) << message;
  }
  EXPECT_EQ(out.data, std::vector<float>{1.0f}) << "a refused observation leaves the buffer as it was";
}

TEST(ProtoConvert, SpecsRoundTripEveryFieldForBothActionKinds) {
  for (const sim::ActionKind kind : {sim::ActionKind::kSpatialMap, sim::ActionKind::kSteeringCommands}) {
    sim::EnvSpec spec;
    spec.channels = 3;
    spec.height = 96;
    spec.width = 95;
    spec.channel_names = {"overhead_map", "", "position_x \xc3\xa9"};
    spec.num_actions = IntLimits::max();
    spec.action_kind = kind;
    v1::EnvSpec proto;
    SpecToProto(spec, &proto);
    ASSERT_EQ(proto.observation_shape_size(), 3);
    EXPECT_EQ(proto.observation_shape(0), 3u);
    EXPECT_EQ(proto.observation_shape(1), 96u);
    EXPECT_EQ(proto.observation_shape(2), 95u);
    EXPECT_EQ(proto.action_kind(), kind == sim::ActionKind::kSteeringCommands ? v1::ACTION_KIND_STEERING_COMMANDS
                                                                              : v1::ACTION_KIND_SPATIAL_MAP);
    const sim::EnvSpec back = SpecFromProto(proto);
    EXPECT_EQ(back.channels, 3);
    EXPECT_EQ(back.height, 96);
    EXPECT_EQ(back.width, 95);
    EXPECT_EQ(back.channel_names, spec.channel_names);
    EXPECT_EQ(back.num_actions, IntLimits::max());
    EXPECT_EQ(back.action_kind, kind);
    // Written again over a used message, nothing of the old one stays.
    sim::EnvSpec fewer = spec;
    fewer.channel_names = {"only"};
    SpecToProto(fewer, &proto);
    EXPECT_EQ(proto.observation_shape_size(), 3);
    EXPECT_EQ(SpecFromProto(proto).channel_names, (std::vector<std::string>{"only"}));
  }
}

TEST(ProtoConvert, AnUnspecifiedActionKindReadsAsTheSpatialMap) {
  v1::EnvSpec proto;
  for (int k = 0; k < 3; ++k) proto.add_observation_shape(1);
  proto.set_action_kind(v1::ACTION_KIND_UNSPECIFIED);
  EXPECT_EQ(SpecFromProto(proto).action_kind, sim::ActionKind::kSpatialMap);
}

TEST(ProtoConvert, ASpecShapeThatIsNotThreeDimensionsIsRefusedNamingItsCount) {
  for (const int dimensions : {0, 2, 4}) {
    v1::EnvSpec proto;
    for (int k = 0; k < dimensions; ++k) proto.add_observation_shape(8);
    try {
      SpecFromProto(proto);
      FAIL() << dimensions << " dimensions were accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("has " + std::to_string(dimensions) + " dimensions"), std::string::npos)
          << error.what();
    }
  }
}

// Every field a distinct value, the extremes among them.
sim::StepResult EdgeValuedStep() {
  sim::StepResult result;
  result.observation = EdgeValuedObservation();
  sim::StepInfo& info = result.info;
  info.reward = -0.75;
  info.done = true;
  info.truncated = true;
  info.ministeps = Limits::denorm_min();
  info.distance_m = Limits::max();
  info.cubes = IntLimits::max();
  info.cubes_out_of_play = IntLimits::min();
  info.cumulative_cubes = 7;
  info.cumulative_distance_m = Limits::infinity();
  info.cumulative_reward = -Limits::infinity();
  info.collision = true;
  info.nonmovement = true;
  info.inactivity = 99;
  info.physics_steps = 800;
  info.steps = -1;
  return result;
}

void ExpectSameInfo(const sim::StepInfo& a, const sim::StepInfo& b) {
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.done, b.done);
  EXPECT_EQ(a.truncated, b.truncated);
  EXPECT_EQ(a.ministeps, b.ministeps);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.cubes, b.cubes);
  EXPECT_EQ(a.cubes_out_of_play, b.cubes_out_of_play);
  EXPECT_EQ(a.cumulative_cubes, b.cumulative_cubes);
  EXPECT_EQ(a.cumulative_distance_m, b.cumulative_distance_m);
  EXPECT_EQ(a.cumulative_reward, b.cumulative_reward);
  EXPECT_EQ(a.collision, b.collision);
  EXPECT_EQ(a.nonmovement, b.nonmovement);
  EXPECT_EQ(a.inactivity, b.inactivity);
  EXPECT_EQ(a.physics_steps, b.physics_steps);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(ProtoConvert, StepResultsRoundTripEveryFieldWithRewardDoneAndTruncatedBesideTheInfo) {
  const sim::StepResult step = EdgeValuedStep();
  v1::StepResponse proto;
  StepResultToProto(step, &proto);
  EXPECT_EQ(proto.reward(), -0.75);
  EXPECT_TRUE(proto.done());
  EXPECT_TRUE(proto.truncated());
  EXPECT_EQ(proto.info().distance(), Limits::max());
  EXPECT_EQ(proto.info().cubes_out_of_play(), IntLimits::min());
  EXPECT_EQ(proto.info().steps(), -1);
  EXPECT_EQ(proto.observation().data().size(), step.observation.data.size() * 4);
  sim::StepResult back;
  StepResultFromProto(proto, back);
  ExpectSameInfo(back.info, step.info);
  ASSERT_EQ(back.observation.data.size(), step.observation.data.size());
  EXPECT_EQ(std::memcmp(back.observation.data.data(), step.observation.data.data(), step.observation.data.size() * 4),
            0);

  // And the opposite values, so that no field is stuck at one of them.
  sim::StepResult opposite;
  opposite.info.reward = Limits::quiet_NaN();
  opposite.info.cubes = IntLimits::min();
  opposite.info.cubes_out_of_play = IntLimits::max();
  opposite.info.ministeps = -Limits::max();
  v1::StepResponse again;
  StepResultToProto(opposite, &again);
  sim::StepResult opposite_back;
  StepResultFromProto(again, opposite_back);
  EXPECT_TRUE(std::isnan(opposite_back.info.reward));
  opposite.info.reward = opposite_back.info.reward = 0.0;  // NaN equals nothing
  ExpectSameInfo(opposite_back.info, opposite.info);
  EXPECT_TRUE(opposite_back.observation.data.empty());
}

TEST(ProtoConvert, StepInfoAloneCarriesEverythingButRewardDoneAndTruncated) {
  const sim::StepInfo info = EdgeValuedStep().info;
  v1::StepInfo proto;
  StepInfoToProto(info, &proto);
  EXPECT_EQ(proto.ministeps(), info.ministeps);
  EXPECT_EQ(proto.distance(), info.distance_m);
  EXPECT_EQ(proto.cubes(), info.cubes);
  EXPECT_EQ(proto.cumulative_cubes(), info.cumulative_cubes);
  EXPECT_EQ(proto.cumulative_distance(), info.cumulative_distance_m);
  EXPECT_EQ(proto.cumulative_reward(), info.cumulative_reward);
  EXPECT_EQ(proto.collision(), info.collision);
  EXPECT_EQ(proto.inactivity(), info.inactivity);
  EXPECT_EQ(proto.cubes_out_of_play(), info.cubes_out_of_play);
  EXPECT_EQ(proto.nonmovement(), info.nonmovement);
  EXPECT_EQ(proto.physics_steps(), info.physics_steps);
  EXPECT_EQ(proto.steps(), info.steps);
}

TEST(ProtoConvert, ScenesRoundTripEveryCubeAndObstacle) {
  sim::SceneSnapshot scene;
  scene.room_length_m = 2.0;
  scene.room_width_m = Limits::max();
  scene.receptacle_center_m = {-0.85, 0.35};
  scene.receptacle_width_m = 0.15;
  scene.robot = {0.1, -Limits::infinity(), -3.14159};
  scene.cubes = {{{0.2, 0.3, 0.4}, 0.022, false}, {{-0.5, -0.6, Limits::lowest()}, -1.0, true}};
  scene.obstacles = {{{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}}}, {}, {{{-2.0, Limits::denorm_min()}}}};
  v1::GetSceneResponse proto;
  SceneToProto(scene, &proto);
  EXPECT_EQ(proto.cubes_size(), 2);
  EXPECT_EQ(proto.obstacles_size(), 3);
  EXPECT_EQ(proto.receptacle_center().x(), -0.85);
  EXPECT_EQ(proto.robot().heading(), -3.14159);
  EXPECT_TRUE(proto.cubes(1).removed());
  const sim::SceneSnapshot back = SceneFromProto(proto);
  EXPECT_EQ(back.room_length_m, 2.0);
  EXPECT_EQ(back.room_width_m, Limits::max());
  EXPECT_EQ(back.receptacle_center_m, scene.receptacle_center_m);
  EXPECT_EQ(back.receptacle_width_m, 0.15);
  EXPECT_EQ(back.robot, scene.robot);
  ASSERT_EQ(back.cubes.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(back.cubes[c].pose, scene.cubes[c].pose) << "cube " << c;
    EXPECT_EQ(back.cubes[c].z_m, scene.cubes[c].z_m) << "cube " << c;
    EXPECT_EQ(back.cubes[c].removed, scene.cubes[c].removed) << "cube " << c;
  }
  ASSERT_EQ(back.obstacles.size(), 3u);
  for (std::size_t o = 0; o < 3; ++o)
    EXPECT_EQ(back.obstacles[o].polygon_m, scene.obstacles[o].polygon_m) << "obstacle " << o;
}

TEST(ProtoConvert, AnEmptySceneRoundTrips) {
  v1::GetSceneResponse proto;
  SceneToProto(sim::SceneSnapshot{}, &proto);
  const sim::SceneSnapshot back = SceneFromProto(proto);
  EXPECT_EQ(back.room_length_m, 0.0);
  EXPECT_EQ(back.robot, sim::Pose2{});
  EXPECT_TRUE(back.cubes.empty());
  EXPECT_TRUE(back.obstacles.empty());
}

}  // namespace
}  // namespace sam::wire

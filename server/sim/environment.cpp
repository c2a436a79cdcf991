#include "server/sim/environment.h"

#include <chrono>
#include <cmath>
#include <string>

#include "server/sim/actions.h"
#include "server/sim/camera.h"
#include "server/sim/configuration_space.h"
#include "server/sim/constants.h"
#include "server/sim/layout.h"
#include "server/sim/overhead_map.h"
#include "server/sim/random.h"
#include "server/sim/rewards.h"
#include "server/sim/shortest_path_field.h"
#include "server/sim/state.h"
#include "server/sim/step_bookkeeping.h"
#include "server/sim/text_values.h"
#include "server/sim/world.h"

namespace sam::sim {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

class ScopedTimer {
 public:
  explicit ScopedTimer(double& total_ms) : total_ms_(total_ms), start_(Clock::now()) {}
  ~ScopedTimer() { total_ms_ += MillisecondsSince(start_); }

 private:
  double& total_ms_;
  Clock::time_point start_;
};

EnvSpec MakeSpec(const EnvConfig& config) {
  EnvSpec spec;
  spec.channel_names = ChannelNames(config);
  spec.channels = static_cast<int>(spec.channel_names.size());
  spec.height = kLocalMapSize_px;
  spec.width = kLocalMapSize_px;
  spec.num_actions = NumActions(config);
  spec.action_kind = config.use_steering_commands ? ActionKind::kSteeringCommands : ActionKind::kSpatialMap;
  return spec;
}

const EnvConfig& Validated(const EnvConfig& config) {
  ValidateConfig(config);
  return config;
}

}  // namespace

class Environment::Impl {
 public:
  explicit Impl(const EnvConfig& config)
      : config_(Validated(config)),
        spec_(MakeSpec(config_)),
        random_(config_.random_seed.value_or(0)),
        geometry_(config_.room_length, config_.room_width),
        receptacle_(ReceptacleCenter(config_.room_length, config_.room_width)),
        maps_(geometry_),
        cspace_(geometry_, config_.room_length, config_.room_width),
        state_builder_(config_, geometry_, receptacle_),
        cube_rewards_(config_, receptacle_) {}

  const Observation& Reset(std::optional<std::uint64_t> seed) {
    timings_ = StepTimings{};
    const auto start = Clock::now();
    if (seed) random_.Seed(*seed);
    return StartEpisode(GenerateRoomLayout(config_, random_), /*settle=*/true, start);
  }

  const Observation& ResetToScene(const ExplicitScene& scene) {
    timings_ = StepTimings{};
    const auto start = Clock::now();
    return StartEpisode(LayoutFromScene(scene, config_), /*settle=*/false, start);
  }

  const Observation& StartEpisode(RoomLayout layout, bool settle, Clock::time_point start) {
    layout_ = std::move(layout);
    {
      ScopedTimer timer(timings_.physics_ms);
      active_ = false;
      world_ = std::make_unique<World>(layout_);
      world_->SetAbandonFlag(abandon_);
      if (settle) world_->SettleUntilStill(kActionPhysicsStepLimit, random_);
    }
    {
      ScopedTimer timer(timings_.render_ms);
      camera_.SetStaticScene(layout_);
    }
    maps_.Clear();
    cspace_.Clear();
    receptacle_field_version_ = kNoVersion;
    robot_field_version_ = kNoVersion;
    Observe();
    RefreshFieldsAndState();
    result_.info = StepInfo{};
    inactivity_ = 0;
    active_ = true;
    reset_once_ = true;
    timings_.total_ms = MillisecondsSince(start);
    return result_.observation;
  }

  const StepResult& Step(int action) {
    if (action < 0 || action >= spec_.num_actions) {
      throw InvalidActionError("Environment::Step: action " + std::to_string(action) + " is outside [0, " +
                               std::to_string(spec_.num_actions) + ")");
    }
    if (!reset_once_) throw EpisodeStateError("Environment::Step: called before the first Reset");
    if (!active_) throw EpisodeStateError("Environment::Step: the episode has ended; call Reset");
    timings_ = StepTimings{};
    const auto start = Clock::now();
    StepInfo info;
    info.steps = result_.info.steps + 1;

    // Plan.
    const Pose2 initial = world_->RobotPose();
    const Vec2 blade_target = DecodeBladeTarget(config_, action, initial);
    Waypoints plan;
    {
      ScopedTimer timer(timings_.paths_ms);
      if (config_.use_shortest_path_movement) EnsureRobotField(initial);
      plan = PlanWaypoints(config_, initial, blade_target, cspace_, &robot_field_);
    }

    // The cubes' partial-reward distances before anything moves (rewards.h).
    if (config_.use_shortest_path_partial_rewards && config_.partial_rewards_scale != 0.0) {
      ScopedTimer timer(timings_.paths_ms);
      EnsureReceptacleField();
    }
    cube_rewards_.Start(CubesInPlay(), cspace_, receptacle_field_);

    // Drive along the waypoints. An abandoned step leaves the world mid-action: the episode ends.
    double distance_m = 0.0;
    double completed_segments_m = 0.0;
    int physics_steps = 0;
    try {
      Execute(plan, distance_m, completed_segments_m, physics_steps, info.collision);
      ScopedTimer timer(timings_.physics_ms);
      physics_steps += world_->SettleUntilStill(kActionPhysicsStepLimit, random_);
    } catch (const StepAbandonedError&) {
      active_ = false;
      cube_rewards_.Abandon();
      throw;
    }

    // Cubes: out of play, partial rewards, delivered.
    const CubeStepOutcome cubes = cube_rewards_.Finish(CubesInPlay(), cspace_, receptacle_field_);
    for (int c : cubes.out_of_play) world_->RemoveCube(c);
    for (int c : cubes.delivered) world_->RemoveCube(c);
    info.cubes_out_of_play = static_cast<int>(cubes.out_of_play.size());
    info.cubes = static_cast<int>(cubes.delivered.size());

    Observe();
    RefreshFieldsAndState();

    // Bookkeeping.
    StepEnd end;
    end.cube_reward = cubes.reward;
    end.distance_m = distance_m;
    end.completed_segments_m = completed_segments_m;
    end.turn_rad = HeadingDifference(initial.heading_rad, world_->RobotPose().heading_rad);
    for (int c = 0; c < world_->num_cubes(); ++c) end.remaining_cubes += world_->CubeRemoved(c) ? 0 : 1;
    FinishStepInfo(config_, result_.info, end, inactivity_, info);
    info.physics_steps = physics_steps;
    result_.info = info;
    active_ = !info.done;
    timings_.total_ms = MillisecondsSince(start);
    return result_;
  }

  // --- mirror hooks -------------------------------------------------------------------------
  void RequireWorld(const char* function) const {
    if (!world_) throw EpisodeStateError(std::string("Environment::") + function + ": called before the first Reset");
  }
  void RequireCube(const char* function, int index) const {
    RequireWorld(function);
    if (index < 0 || index >= world_->num_cubes()) {
      throw EpisodeStateError(std::string("Environment::") + function + ": cube index " + std::to_string(index) +
                              " is outside [0, " + std::to_string(world_->num_cubes()) + ")");
    }
  }

  ActionPlan PlanAction(int action) const {
    RequireWorld("PlanAction");
    if (action < 0 || action >= spec_.num_actions) {
      throw InvalidActionError("Environment::PlanAction: action " + std::to_string(action) + " is outside [0, " +
                               std::to_string(spec_.num_actions) + ")");
    }
    const Pose2 robot = world_->RobotPose();
    ActionPlan result;
    result.blade_target_m = DecodeBladeTarget(config_, action, robot);
    if (config_.use_shortest_path_movement) EnsureRobotField(robot);
    const Waypoints plan = PlanWaypoints(config_, robot, result.blade_target_m, cspace_, &robot_field_);
    result.waypoints_m = plan.positions;
    result.backs_up_to_last_waypoint = plan.last_move_sign < 0;
    result.straight_line = plan.straight_line;
    return result;
  }

  double PartialRewardDistance_m(int cube_index) {
    RequireCube("PartialRewardDistance_m", cube_index);
    const bool shortest_path = config_.use_shortest_path_partial_rewards;
    if (shortest_path) EnsureReceptacleField();
    return CubeDistanceToReceptacle_m(config_, world_->CubePose(cube_index).pose.position(), receptacle_,
                                      shortest_path ? &cspace_ : nullptr, &receptacle_field_);
  }

  void StartCubeRewards() {
    RequireWorld("StartCubeRewards");
    if (config_.use_shortest_path_partial_rewards && config_.partial_rewards_scale != 0.0) EnsureReceptacleField();
    cube_rewards_.Start(CubesInPlay(), cspace_, receptacle_field_);
  }

  CubeStepOutcome FinishCubeRewards(const std::set<int>& delivered) {
    RequireWorld("FinishCubeRewards");
    return cube_rewards_.Finish(CubesInPlay(), cspace_, receptacle_field_, delivered);
  }

  const Observation& UpdateMapsFromCurrentPoses() {
    RequireWorld("UpdateMapsFromCurrentPoses");
    Observe();
    RefreshFieldsAndState();
    return result_.observation;
  }

  void DriveRobotWithVelocity(double forward_m_per_s, double turn_rad_per_s, double duration_s) {
    RequireWorld("DriveRobotWithVelocity");
    if (!std::isfinite(forward_m_per_s) || !std::isfinite(turn_rad_per_s) || !std::isfinite(duration_s) ||
        duration_s <= 0 || duration_s > 10) {
      throw std::invalid_argument("Environment::DriveRobotWithVelocity: forward " + FormatDoubleText(forward_m_per_s) +
                                  " m/s, turn " + FormatDoubleText(turn_rad_per_s) + " rad/s, duration " +
                                  FormatDoubleText(duration_s) +
                                  " s: velocities must be finite and the duration in (0, 10] s");
    }
    const int steps = std::max(1, static_cast<int>(std::lround(duration_s / kPhysicsTimeStep_s)));
    // The drive closes a fixed fraction of its error per step, so the target leads by 1/fraction steps.
    const double lead = kPhysicsTimeStep_s / kDriveCorrectionPerStep;
    for (int k = 0; k < steps; ++k) {
      const Pose2 pose = world_->RobotPose();
      const double heading = pose.heading_rad + turn_rad_per_s * kPhysicsTimeStep_s / 2;
      const Pose2 target{pose.x_m + forward_m_per_s * lead * std::cos(heading),
                         pose.y_m + forward_m_per_s * lead * std::sin(heading),
                         WrapHeading(pose.heading_rad + turn_rad_per_s * lead)};
      world_->Step(target, kRobotDriveForce_N);
    }
  }

  SceneSnapshot Scene() const {
    SceneSnapshot scene;
    scene.room_length_m = config_.room_length;
    scene.room_width_m = config_.room_width;
    scene.receptacle_center_m = receptacle_;
    scene.receptacle_width_m = kReceptacleWidth_m;
    if (!world_) return scene;
    scene.robot = world_->RobotPose();
    for (int c = 0; c < world_->num_cubes(); ++c) {
      const BodyPose3 pose = world_->CubePose(c);
      scene.cubes.push_back(CubeState{pose.pose, pose.z_m, world_->CubeRemoved(c)});
    }
    for (const Obstacle& obstacle : layout_.obstacles) {
      for (auto& polygon : ObstacleFootprints(obstacle))
        scene.obstacles.push_back(ObstacleFootprint{std::move(polygon)});
    }
    return scene;
  }

  const EnvConfig config_;
  const EnvSpec spec_;
  std::unique_ptr<World> world_;
  // The last Reset's or Step's observation and info: Step returns it, Reset its observation.
  StepResult result_;
  StepTimings timings_;
  bool active_ = false;
  bool reset_once_ = false;
  const std::atomic<bool>* abandon_ = nullptr;

 private:
  static constexpr std::uint64_t kNoVersion = ~std::uint64_t{0};

  bool NeedsRobotField() const { return config_.use_shortest_path_channel || config_.use_shortest_path_movement; }
  bool NeedsReceptacleField() const {
    return config_.use_shortest_path_to_receptacle_channel || config_.use_shortest_path_partial_rewards;
  }

  const std::vector<CubeInPlay>& CubesInPlay() {
    cubes_in_play_.clear();
    for (int c = 0; c < world_->num_cubes(); ++c) {
      if (world_->CubeRemoved(c)) continue;
      const BodyPose3 pose = world_->CubePose(c);
      cubes_in_play_.push_back(CubeInPlay{c, pose.pose.position(), pose.z_m});
    }
    return cubes_in_play_;
  }

  // Renders the camera at the robot's pose and adds the view to the maps.
  void Observe() {
    const Pose2 robot = world_->RobotPose();
    cubes_for_render_.clear();
    for (int c = 0; c < world_->num_cubes(); ++c) {
      if (world_->CubeRemoved(c)) continue;
      const BodyPose3 pose = world_->CubePose(c);
      cubes_for_render_.push_back(CubeRenderPose{pose.pose, pose.z_m});
    }
    const CameraImage* image = nullptr;
    {
      ScopedTimer timer(timings_.render_ms);
      image = &camera_.Render(robot, cubes_for_render_);
      ++timings_.renders;
    }
    ScopedTimer timer(timings_.mapping_ms);
    newly_occupied_.clear();
    maps_.Integrate(*image, newly_occupied_);
    if (!newly_occupied_.empty()) cube_rewards_.BeforeConfigurationSpaceChanges(cspace_);
    cspace_.AddOccupiedPixels(newly_occupied_);
  }

  void EnsureRobotField(const Pose2& robot) const {
    const Pixel source = cspace_.NearestFree(geometry_.PositionToPixel(robot.position()));
    if (robot_field_version_ == cspace_.version() && robot_field_.source() == source) return;
    robot_field_.Compute(cspace_.free(), source);
    robot_field_version_ = cspace_.version();
  }

  void EnsureReceptacleField() {
    if (receptacle_field_version_ == cspace_.version()) return;
    receptacle_field_.Compute(cspace_.free(), cspace_.NearestFree(geometry_.PositionToPixel(receptacle_)));
    receptacle_field_version_ = cspace_.version();
  }

  void RefreshFieldsAndState() {
    const Pose2 robot = world_->RobotPose();
    {
      ScopedTimer timer(timings_.paths_ms);
      if (NeedsRobotField()) EnsureRobotField(robot);
      if (NeedsReceptacleField()) EnsureReceptacleField();
    }
    ScopedTimer timer(timings_.mapping_ms);
    state_builder_.Build(robot, maps_, &robot_field_, &receptacle_field_, result_.observation);
  }

  // Turns, then advances, towards each waypoint in turn.
  // `distance_m` is every segment driven, the last one up to where the robot stopped;
  // `completed_segments_m` leaves out a segment that a collision or the step limit cut short.
  void Execute(const Waypoints& plan, double& distance_m, double& completed_segments_m, int& physics_steps,
               bool& collision) {
    const std::vector<Vec2>& w = plan.positions;
    const std::size_t last = w.size() - 1;
    std::size_t index = 1;
    Pose2 pose = world_->RobotPose();
    int steps = 0;
    while (true) {
      const Pose2 previous = pose;
      const Vec2 waypoint = w[index];
      Pose2 target = pose;
      const double heading_error = HeadingDifference(pose.heading_rad, plan.headings_rad[index]);
      if (std::abs(heading_error) > kTurnStep_rad) {
        target.heading_rad = WrapHeading(pose.heading_rad + std::copysign(kTurnStep_rad, heading_error));
      } else if (Distance(pose.position(), waypoint) < kMoveStep_m) {
        target.x_m = waypoint.x_m;
        target.y_m = waypoint.y_m;
      } else {
        const double sign = index == last ? plan.last_move_sign : 1;
        const double heading = std::atan2(sign * (waypoint.y_m - pose.y_m), sign * (waypoint.x_m - pose.x_m));
        target.heading_rad = heading;
        target.x_m += sign * kMoveStep_m * std::cos(heading);
        target.y_m += sign * kMoveStep_m * std::sin(heading);
      }
      {
        ScopedTimer timer(timings_.physics_ms);
        world_->Step(target, kRobotDriveForce_N);
      }
      ++steps;
      pose = world_->RobotPose();

      // As the authors' loop: a collision ends the action after the rest of this physics step's
      // checks, so a robot that stopped at its waypoint in the step it touched an obstacle is
      // credited with the segment, and the map is updated on the step's count.
      const bool hit = Distance(w[index - 1], pose.position()) > kMoveStep_m && world_->RobotTouchesObstacle();
      if (hit) collision = true;
      const double segment_m = Distance(w[index - 1], pose.position());
      const bool stopped =
          Distance(pose.position(), previous.position()) < kNotMovingThreshold_m &&
          std::abs(HeadingDifference(previous.heading_rad, pose.heading_rad)) < kNotTurningThreshold_rad;
      if (stopped) completed_segments_m += segment_m;
      if (stopped || hit) distance_m += segment_m;
      const bool done = hit || (stopped && index == last);
      if (stopped && index != last) ++index;
      if (steps > kActionPhysicsStepLimit) {  // the authors' count: the 801st step ends it
        if (!done) distance_m += Distance(w[index - 1], pose.position());
        break;
      }
      if (steps % kMapUpdatePhysicsSteps == 0) Observe();
      if (done) break;
    }
    physics_steps += steps;
  }

  Random random_;
  MapGeometry geometry_;
  Vec2 receptacle_;
  RoomLayout layout_;
  Camera camera_;
  OverheadMap maps_;
  ConfigurationSpace cspace_;
  StateBuilder state_builder_;
  // A cache: the field from the robot is a function of the configuration space and the robot's
  // pixel, refilled when either changed, so the const PlanAction may refill it.
  mutable ShortestPathField robot_field_;
  mutable std::uint64_t robot_field_version_ = kNoVersion;
  ShortestPathField receptacle_field_;
  std::uint64_t receptacle_field_version_ = kNoVersion;
  int inactivity_ = 0;
  StepCubeRewards cube_rewards_;
  std::vector<CubeRenderPose> cubes_for_render_;
  std::vector<CubeInPlay> cubes_in_play_;
  std::vector<Pixel> newly_occupied_;
};

Environment::Environment(const EnvConfig& config) : impl_(std::make_unique<Impl>(config)) {}
Environment::~Environment() = default;

const EnvConfig& Environment::config() const { return impl_->config_; }
const EnvSpec& Environment::spec() const { return impl_->spec_; }
const Observation& Environment::Reset(std::optional<std::uint64_t> seed) { return impl_->Reset(seed); }
const Observation& Environment::ResetToScene(const ExplicitScene& scene) { return impl_->ResetToScene(scene); }
const StepResult& Environment::Step(int action) { return impl_->Step(action); }
void Environment::SetAbandonFlag(const std::atomic<bool>* flag) {
  impl_->abandon_ = flag;
  if (impl_->world_) impl_->world_->SetAbandonFlag(flag);
}
const Observation& Environment::observation() const { return impl_->result_.observation; }
bool Environment::episode_active() const { return impl_->active_; }
bool Environment::episode_started() const { return impl_->reset_once_; }
const StepInfo& Environment::last_info() const { return impl_->result_.info; }
const StepTimings& Environment::last_timings() const { return impl_->timings_; }
std::optional<SceneSnapshot> Environment::Scene() const { return impl_->Scene(); }

int Environment::num_cubes() const {
  impl_->RequireWorld("num_cubes");
  return impl_->world_->num_cubes();
}
void Environment::SetRobotPose(const Pose2& pose) {
  impl_->RequireWorld("SetRobotPose");
  impl_->world_->SetRobotPose(pose);
}
void Environment::SetCubePose(int cube_index, const Pose2& pose) {
  impl_->RequireCube("SetCubePose", cube_index);
  impl_->world_->SetCubePose(cube_index, pose);
}
void Environment::RemoveCube(int cube_index) {
  impl_->RequireCube("RemoveCube", cube_index);
  impl_->world_->RemoveCube(cube_index);
}
const Observation& Environment::UpdateMapsFromCurrentPoses() { return impl_->UpdateMapsFromCurrentPoses(); }
void Environment::DriveRobotWithVelocity(double forward_m_per_s, double turn_rad_per_s, double duration_s) {
  impl_->DriveRobotWithVelocity(forward_m_per_s, turn_rad_per_s, duration_s);
}
ActionPlan Environment::PlanAction(int action) const { return impl_->PlanAction(action); }
double Environment::PartialRewardDistance_m(int cube_index) { return impl_->PartialRewardDistance_m(cube_index); }
void Environment::StartCubeRewards() { impl_->StartCubeRewards(); }
CubeStepOutcome Environment::FinishCubeRewards(const std::set<int>& delivered) {
  return impl_->FinishCubeRewards(delivered);
}

}  // namespace sam::sim

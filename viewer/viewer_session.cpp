#include "viewer/viewer_session.h"

#include <cmath>
#include <numbers>

#include <spdlog/spdlog.h>

#include "server/pictures/pictures.h"
#include "server/sim/actions.h"

namespace sam::viewer {
namespace {

nlohmann::json InfoJson(const sim::StepInfo& info) {
  return {{"reward", info.reward},
          {"done", info.done},
          {"truncated", info.truncated},
          {"ministeps", info.ministeps},
          {"distance_m", info.distance_m},
          {"cubes", info.cubes},
          {"cubes_out_of_play", info.cubes_out_of_play},
          {"collision", info.collision},
          {"nonmovement", info.nonmovement},
          {"inactivity", info.inactivity},
          {"physics_steps", info.physics_steps},
          {"steps", info.steps}};
}

nlohmann::json PoseJson(const sim::Pose2& pose) {
  return {{"x_m", pose.x_m}, {"y_m", pose.y_m}, {"heading_rad", pose.heading_rad}};
}

}  // namespace

int SteeringAction(Steer steer, int num_actions) {
  const double turn = steer == Steer::kLeft      ? std::numbers::pi / 2
                      : steer == Steer::kForward ? 0.0
                      : steer == Steer::kRight   ? -std::numbers::pi / 2
                                                 : -std::numbers::pi;
  return sim::SteeringCommandNearest(turn, num_actions);
}

nlohmann::json ErrorJson(const std::exception& error) {
  if (const auto* rpc = dynamic_cast<const client::EnvClientError*>(&error)) {
    return {{"code", client::RpcCodeName(rpc->code())}, {"message", rpc->server_message()}, {"rpc", rpc->rpc()}};
  }
  if (const auto* own = dynamic_cast<const ViewerError*>(&error))
    return {{"code", own->code()}, {"message", own->what()}};
  return {{"code", "INTERNAL"}, {"message", error.what()}};
}

ViewerSession::ViewerSession(std::shared_ptr<client::EnvClient> client, SessionOptions options)
    : client_(std::move(client)), options_(std::move(options)) {
  const client::CreatedEnv created = client_->CreateEnv(options_.request);
  env_id_ = created.env_id;
  spec_ = created.spec;
  try {
    std::lock_guard lock(mutex_);
    ResetLocked(options_.seed);
  } catch (...) {
    try {
      client_->CloseEnv(env_id_);
    } catch (const std::exception&) {
    }
    throw;
  }
  run_thread_ = std::thread([this] { RunLoop(); });
}

ViewerSession::~ViewerSession() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    running_ = false;
  }
  wake_.notify_all();
  run_thread_.join();
  try {
    client_->CloseEnv(env_id_);
  } catch (const std::exception& error) {
    spdlog::warn("sam_viewer: closing {} failed: {}", env_id_, error.what());
  }
}

const std::string& ViewerSession::address() const { return client_->options().address; }

void ViewerSession::SetModel(std::unique_ptr<learner::QFunction> model, std::string name) {
  std::lock_guard lock(mutex_);
  if (model && model->num_actions() != spec_.num_actions) {
    throw ViewerError("INVALID_ARGUMENT", "the model '" + name + "' has " + std::to_string(model->num_actions()) +
                                              " actions, the environment " + std::to_string(spec_.num_actions));
  }
  model_ = std::move(model);
  model_name_ = model_ ? std::move(name) : std::string();
  q_version_ = 0;
}

template <typename Call>
auto ViewerSession::Guarded(Call&& call) -> decltype(call()) {
  std::lock_guard lock(mutex_);
  try {
    return call();
  } catch (const std::exception& error) {
    last_error_ = ErrorJson(error);
    throw;
  }
}

nlohmann::json ViewerSession::State() {
  std::lock_guard lock(mutex_);
  return StateLocked();
}

nlohmann::json ViewerSession::Step(int action) {
  return Guarded([&] { return StepLocked(action, "action"); });
}

nlohmann::json ViewerSession::StepPixel(int row, int col) {
  return Guarded([&] {
    if (spec_.action_kind != sim::ActionKind::kSpatialMap) {
      throw ViewerError("FAILED_PRECONDITION",
                        "this environment takes steering commands, not pixels: use the arrow keys");
    }
    if (row < 0 || row >= spec_.height || col < 0 || col >= spec_.width) {
      throw ViewerError("INVALID_ARGUMENT", "pixel (" + std::to_string(row) + ", " + std::to_string(col) +
                                                ") is outside the " + std::to_string(spec_.height) + "x" +
                                                std::to_string(spec_.width) + " map");
    }
    return StepLocked(row * spec_.width + col, "pixel");
  });
}

nlohmann::json ViewerSession::StepGreedy() {
  return Guarded([&] { return StepLocked(GreedyActionLocked(), "greedy"); });
}

nlohmann::json ViewerSession::StepSteer(Steer steer) {
  return Guarded([&] {
    if (spec_.action_kind != sim::ActionKind::kSteeringCommands) {
      throw ViewerError("FAILED_PRECONDITION",
                        "this environment takes pixels of the spatial action map: click the state");
    }
    return StepLocked(SteeringAction(steer, spec_.num_actions), "steer");
  });
}

nlohmann::json ViewerSession::Reset(std::optional<std::uint64_t> seed) {
  return Guarded([&] {
    ResetLocked(seed);
    return StateLocked();
  });
}

void ViewerSession::SetRunning(bool on) {
  Guarded([&] {
    if (on && !model_)
      throw ViewerError("FAILED_PRECONDITION", "running needs a model: start sam_viewer with --model policy.pt");
    if (on && done_) throw ViewerError("FAILED_PRECONDITION", "the episode is over: reset first");
    running_ = on;
  });
  wake_.notify_all();
}

std::vector<unsigned char> ViewerSession::ChannelPng(int channel) {
  std::lock_guard lock(mutex_);
  if (channel < 0 || channel >= observation_.channels) {
    throw ViewerError("NOT_FOUND", "no channel " + std::to_string(channel) + " (the state has " +
                                       std::to_string(observation_.channels) + ")");
  }
  std::optional<pictures::ActionPixel> mark;
  if (last_action_ && spec_.action_kind == sim::ActionKind::kSpatialMap) {
    mark = pictures::ActionPixel{*last_action_ / spec_.width, *last_action_ % spec_.width};
  }
  return pictures::EncodePng(pictures::ChannelPicture(observation_, channel, mark, options_.picture_scale));
}

std::vector<unsigned char> ViewerSession::ScenePng() {
  std::lock_guard lock(mutex_);
  if (!scene_) throw ViewerError("NOT_FOUND", "the server gives no scene");
  return pictures::EncodePng(pictures::ScenePicture(*scene_, path_, 320));
}

std::vector<unsigned char> ViewerSession::QMapPng() {
  std::lock_guard lock(mutex_);
  if (!model_) throw ViewerError("NOT_FOUND", "no model: start sam_viewer with --model policy.pt");
  if (spec_.action_kind != sim::ActionKind::kSpatialMap) {
    throw ViewerError("NOT_FOUND", "steering commands have no Q map (their Q values are in /api/state)");
  }
  const int greedy = GreedyActionLocked();
  return pictures::EncodePng(pictures::QValuePicture(observation_, QValuesLocked(),
                                                     pictures::ActionPixel{greedy / spec_.width, greedy % spec_.width},
                                                     options_.picture_scale));
}

std::string ViewerSession::CameraPng() {
  std::lock_guard lock(mutex_);
  return camera_png_;
}

nlohmann::json ViewerSession::StepLocked(int action, const std::string& how) {
  if (done_) throw ViewerError("FAILED_PRECONDITION", "the episode is over: reset first");
  sim::StepResult result = client_->Step(env_id_, action);
  observation_ = std::move(result.observation);
  last_info_ = result.info;
  last_action_ = action;
  last_action_how_ = how;
  done_ = result.info.done;
  ++version_;
  ++total_steps_;
  last_error_ = nullptr;
  FetchSceneLocked();
  if (done_) running_ = false;
  return StateLocked();
}

void ViewerSession::ResetLocked(std::optional<std::uint64_t> seed) {
  try {
    observation_ = client_->Reset(env_id_, seed);
  } catch (const client::EnvClientError& error) {
    if (error.code() != client::RpcCode::kNotFound) throw;
    // The server forgot the instance (its idle timeout, or a restart): make a new one.
    spdlog::warn("sam_viewer: {}; creating a new instance", error.what());
    const client::CreatedEnv created = client_->CreateEnv(options_.request);
    env_id_ = created.env_id;
    spec_ = created.spec;
    observation_ = client_->Reset(env_id_, seed);
  }
  running_ = false;
  last_info_.reset();
  last_action_.reset();
  last_action_how_.clear();
  done_ = false;
  ++version_;
  ++episode_;
  episode_seed_ = seed;
  last_error_ = nullptr;
  path_.clear();
  FetchSceneLocked();
}

void ViewerSession::FetchSceneLocked() {
  scene_.reset();
  camera_png_.clear();
  if (!scene_supported_) return;
  try {
    scene_ = client_->GetScene(env_id_, &camera_png_);
    path_.push_back({scene_->robot.x_m, scene_->robot.y_m});
  } catch (const client::EnvClientError& error) {
    if (error.code() != client::RpcCode::kUnimplemented) throw;
    scene_supported_ = false;  // a server of an older contract: no scene, the rest works
  }
}

const std::vector<float>& ViewerSession::QValuesLocked() {
  if (q_version_ != version_) {
    q_values_ = model_->QValues(observation_.data.data(), 1);
    q_version_ = version_;
  }
  return q_values_;
}

int ViewerSession::GreedyActionLocked() {
  if (!model_)
    throw ViewerError("FAILED_PRECONDITION",
                      "the greedy action needs a model: start sam_viewer with --model policy.pt");
  const auto& q = QValuesLocked();
  return learner::Argmax(q.data(), static_cast<int>(q.size()));
}

nlohmann::json ViewerSession::StateLocked() {
  nlohmann::json spec = {{"channels", spec_.channels},
                         {"height", spec_.height},
                         {"width", spec_.width},
                         {"channel_names", spec_.channel_names},
                         {"num_actions", spec_.num_actions},
                         {"action_kind",
                          spec_.action_kind == sim::ActionKind::kSpatialMap ? "spatial_map" : "steering"}};
  nlohmann::json state = {{"server", address()},
                          {"env_id", env_id_},
                          {"env_name", options_.request.env_name},
                          {"spec", spec},
                          {"steering", spec_.action_kind == sim::ActionKind::kSteeringCommands},
                          {"version", version_},
                          {"episode", episode_},
                          {"episode_seed", episode_seed_ ? nlohmann::json(*episode_seed_) : nlohmann::json(nullptr)},
                          {"total_steps", total_steps_},
                          {"done", done_},
                          {"running", running_.load()},
                          {"model", model_ ? nlohmann::json(model_name_) : nlohmann::json(nullptr)},
                          {"scene", scene_.has_value()},
                          {"camera_view", !camera_png_.empty()},
                          {"error", last_error_}};
  state["info"] = last_info_ ? InfoJson(*last_info_) : nlohmann::json(nullptr);
  const sim::StepInfo totals = last_info_.value_or(sim::StepInfo{});
  state["totals"] = {{"steps", totals.steps},
                     {"reward", totals.cumulative_reward},
                     {"cubes", totals.cumulative_cubes},
                     {"distance_m", totals.cumulative_distance_m}};
  nlohmann::json action = nullptr;
  if (last_action_) {
    action = {{"action", *last_action_}, {"how", last_action_how_}};
    if (spec_.action_kind == sim::ActionKind::kSpatialMap) {
      action["pixel"] = {*last_action_ / spec_.width, *last_action_ % spec_.width};
    }
  }
  state["last_action"] = action;
  state["robot"] = scene_ ? PoseJson(scene_->robot) : nlohmann::json(nullptr);
  state["greedy"] = nullptr;
  if (model_ && !done_) {
    try {
      const int greedy = GreedyActionLocked();
      const auto& q = QValuesLocked();
      nlohmann::json greedy_json = {{"action", greedy}, {"q", q[greedy]}};
      if (spec_.action_kind == sim::ActionKind::kSpatialMap) {
        greedy_json["pixel"] = {greedy / spec_.width, greedy % spec_.width};
      } else {
        greedy_json["q_values"] = q;
      }
      state["greedy"] = greedy_json;
    } catch (const std::exception& error) {
      state["error"] = ErrorJson(error);
    }
  }
  return state;
}

void ViewerSession::RunLoop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, options_.run_interval, [&] { return stopping_; });
    if (stopping_ || !running_) continue;
    try {
      StepLocked(GreedyActionLocked(), "run");
    } catch (const std::exception& error) {
      last_error_ = ErrorJson(error);
      running_ = false;
    }
  }
}

}  // namespace sam::viewer

// What sam_viewer shows and does, without HTTP: one instance on one server of the sam.v1
// contract (the simulator or the robot bridge), stepped by clicked pixels, the greedy action
// of an optional model, steering keys, or a loop that runs the model; the pictures of it as PNG.
//
// Thread-safe: every public method takes one lock, so the HTTP handlers and the run loop may
// call at once. An error of the environment server is an EnvClientError (code, RPC, server's
// message); it is also kept as the last error, shown on the page, and the session stays usable.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "learner/q_networks/q_function.h"
#include "server/client/env_client.h"

namespace sam::viewer {

// A request the viewer itself refuses (a pixel outside the map, greedy without a model...).
// `code` is a gRPC code name, like the server's errors: INVALID_ARGUMENT, FAILED_PRECONDITION.
class ViewerError : public std::runtime_error {
 public:
  ViewerError(std::string code, const std::string& message) : std::runtime_error(message), code_(std::move(code)) {}
  const std::string& code() const { return code_; }

 private:
  std::string code_;
};

struct SessionOptions {
  client::EnvRequest request;                   // preset (empty = the server's default) and overrides
  std::optional<std::uint64_t> seed;            // of the first episode; later resets take their own
  std::chrono::milliseconds run_interval{100};  // pause between two steps of the run loop
  int picture_scale = 4;                        // screen pixels per state pixel in the channel and Q pictures
};

enum class Steer { kLeft, kForward, kRight, kBack };

// The steering command among `num_actions` turns closest to `steer` (action a turns the robot by
// pi/2 - a * 2pi / num_actions, see server/sim/actions.cpp): left 0, forward N/4, right N/2, back 3N/4.
int SteeringAction(Steer steer, int num_actions);

class ViewerSession {
 public:
  // Creates the instance and resets it (with options.seed). Throws EnvClientError.
  ViewerSession(std::shared_ptr<client::EnvClient> client, SessionOptions options);
  ~ViewerSession();  // stops the run loop, closes the instance (best effort)
  ViewerSession(const ViewerSession&) = delete;
  ViewerSession& operator=(const ViewerSession&) = delete;

  // The model the greedy action and the Q map come from; its num_actions must match the spec
  // (throws ViewerError otherwise). `name` is shown on the page (e.g. the file).
  void SetModel(std::unique_ptr<learner::QFunction> model, std::string name);

  const sim::EnvSpec& spec() const { return spec_; }
  const std::string& address() const;

  // Everything the page shows, as JSON: see docs/VIEWER.md.
  nlohmann::json State();

  // Each returns State() after the step. Throw EnvClientError or ViewerError.
  nlohmann::json Step(int action);
  nlohmann::json StepPixel(int row, int col);  // action row * width + col (spatial action maps only)
  nlohmann::json StepGreedy();
  nlohmann::json StepSteer(Steer steer);  // steering-command environments only
  // A new episode (a new instance when the server no longer knows ours, e.g. after its idle timeout).
  nlohmann::json Reset(std::optional<std::uint64_t> seed);

  // The run loop steps greedily every run_interval until turned off, the episode ends or a step
  // fails (then the error is the last error). Needs a model.
  void SetRunning(bool on);
  bool running() const { return running_; }

  // Pictures, PNG bytes.
  std::vector<unsigned char> ChannelPng(int channel);  // ViewerError for a channel not in the spec
  std::vector<unsigned char> ScenePng();               // ViewerError when the server gives no scene
  std::vector<unsigned char> QMapPng();                // ViewerError without a model or for steering
  std::string CameraPng();                             // empty unless a robot bridge sends one

 private:
  nlohmann::json StepLocked(int action, const std::string& how);
  void ResetLocked(std::optional<std::uint64_t> seed);
  void FetchSceneLocked();
  const std::vector<float>& QValuesLocked();
  int GreedyActionLocked();
  nlohmann::json StateLocked();
  void RunLoop();
  template <typename Call>
  auto Guarded(Call&& call) -> decltype(call());

  std::shared_ptr<client::EnvClient> client_;
  SessionOptions options_;
  std::mutex mutex_;
  std::string env_id_;
  sim::EnvSpec spec_;
  sim::Observation observation_;
  std::optional<sim::StepInfo> last_info_;  // none right after a reset
  std::optional<int> last_action_;
  std::string last_action_how_;  // "pixel", "greedy", "steer", "action", "run"
  bool done_ = false;
  std::uint64_t version_ = 0;  // counts observations: the page reloads pictures when it changes
  std::uint64_t episode_ = 0;
  std::optional<std::uint64_t> episode_seed_;
  int total_steps_ = 0;        // steps through this viewer, all episodes
  nlohmann::json last_error_;  // null or {code, message, rpc}

  // Scene (GetScene) of the current observation; unavailable once the server says UNIMPLEMENTED.
  bool scene_supported_ = true;
  std::optional<sim::SceneSnapshot> scene_;
  std::string camera_png_;
  std::vector<sim::Vec2> path_;  // robot origins this episode

  std::unique_ptr<learner::QFunction> model_;
  std::string model_name_;
  std::vector<float> q_values_;
  std::uint64_t q_version_ = 0;  // version_ the Q values belong to (0 = none)

  std::atomic<bool> running_{false};
  bool stopping_ = false;
  std::condition_variable wake_;
  std::thread run_thread_;
};

// {"code": "NOT_FOUND", "message": server message, "rpc": "Step"} for an EnvClientError, and
// {"code", "message"} for a ViewerError or any other exception.
nlohmann::json ErrorJson(const std::exception& error);

}  // namespace sam::viewer

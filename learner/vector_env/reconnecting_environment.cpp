#include "learner/vector_env/reconnecting_environment.h"

#include <algorithm>
#include <future>

#include <spdlog/spdlog.h>

#include "learner/vector_env/server_connection.h"
#include "learner/vector_env/vector_env.h"

namespace sam::learner {
namespace {

// Errors that retrying does not cure: a bad action is our bug, a wrong token stays wrong.
bool IsLoss(const client::EnvClientError& error) {
  return error.code() != client::RpcCode::kInvalidArgument && error.code() != client::RpcCode::kUnauthenticated &&
         error.code() != client::RpcCode::kPermissionDenied;
}

}  // namespace

ReconnectingEnvironment::ReconnectingEnvironment(std::unique_ptr<sim::EnvironmentInterface> first, Reconnect reconnect,
                                                 std::string address, int slot, std::uint64_t retry_seed, SteadyNow now)
    : instance_(std::move(first)),
      reconnect_(std::move(reconnect)),
      address_(std::move(address)),
      slot_(slot),
      spec_(instance_->spec()),
      now_(std::move(now)),
      next_attempt_(now_()),
      delay_(kFirstRetryDelay) {
  std::seed_seq seed{static_cast<std::uint32_t>(retry_seed), static_cast<std::uint32_t>(retry_seed >> 32),
                     static_cast<std::uint32_t>(slot)};
  jitter_.seed(seed);
}

const sim::Observation& ReconnectingEnvironment::Reset(std::optional<std::uint64_t> seed) {
  try {
    if (!instance_) {
      if (!attempt_.valid()) {
        if (now_() < next_attempt_) throw InstanceLostError("waiting to reconnect to " + address_);
        attempt_ = std::async(std::launch::async, reconnect_);
      }
      if (attempt_.wait_for(kReconnectAttemptWait) != std::future_status::ready) {
        throw InstanceLostError("reconnecting to " + address_);
      }
      instance_ = attempt_.get();  // rethrows the attempt's error
    }
    const sim::Observation& observation = instance_->Reset(seed);
    delay_ = kFirstRetryDelay;
    return observation;
  } catch (const client::EnvClientError& error) {
    if (!IsLoss(error)) throw;
    Lose(error);
  }
}

std::optional<sim::SceneSnapshot> ReconnectingEnvironment::Scene() const {
  if (!instance_) return std::nullopt;
  try {
    return instance_->Scene();
  } catch (const client::EnvClientError& error) {
    spdlog::warn("slot {} ({}): no scene for the video frame: {}", slot_, address_, error.what());
    return std::nullopt;
  }
}

const sim::StepResult& ReconnectingEnvironment::Step(int action) {
  if (!instance_) throw InstanceLostError("instance lost; reset the slot first");
  try {
    const sim::StepResult& result = instance_->Step(action);
    delay_ = kFirstRetryDelay;
    return result;
  } catch (const client::EnvClientError& error) {
    if (!IsLoss(error)) throw;
    Lose(error);
  }
}

void ReconnectingEnvironment::Lose(const client::EnvClientError& error) {
  const auto wait = std::chrono::milliseconds(
      std::uniform_int_distribution<std::int64_t>(delay_.count() / 2, delay_.count())(jitter_));
  spdlog::warn("slot {}: {}; retrying in {} ms", slot_, error.what(), wait.count());
  instance_.reset();
  next_attempt_ = now_() + wait;
  delay_ = std::min(delay_ * 2, kMaxRetryDelay);
  throw InstanceLostError(error.what());
}

}  // namespace sam::learner

#include "tests/robot_bridge/bridge/recording_station.h"

#include <thread>

#include "robot_bridge/bridge/bridge_instance_factory.h"
#include "tests/server/test_server.h"

namespace sam::testing {

void RobotLog::RecordStop(const std::string& cause) {
  std::lock_guard lock(mutex_);
  stops_.emplace_back(cause, std::chrono::steady_clock::now());
  changed_.notify_all();
}

void RobotLog::SetDriving(bool driving) {
  std::lock_guard lock(mutex_);
  driving_ = driving;
  changed_.notify_all();
}

const sim::Observation& RecordingStation::Reset(sim::Environment& mirror, const bridge::StopSignal&) {
  return mirror.Reset(0);
}

const sim::StepResult& RecordingStation::Step(sim::Environment& mirror, int action, const bridge::StopSignal& stop) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(drive_s_);
  log_->SetDriving(true);
  while (!stop.raised() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  log_->SetDriving(false);
  if (stop.raised()) throw sim::StepAbandonedError("the robot was stopped: " + stop.cause());
  return mirror.Step(action);
}

std::optional<RobotLog::TimePoint> RobotLog::WaitForStop(const std::string& cause_prefix, double timeout_s) {
  std::unique_lock lock(mutex_);
  std::optional<TimePoint> found;
  changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
    for (const auto& [cause, at] : stops_) {
      if (cause.rfind(cause_prefix, 0) == 0) {
        found = at;
        return true;
      }
    }
    return false;
  });
  return found;
}

bool RobotLog::WaitUntilDriving(double timeout_s) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return driving_; });
}

std::vector<std::string> RobotLog::stop_causes() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> causes;
  for (const auto& stop : stops_) causes.push_back(stop.first);
  return causes;
}

service::EnvServerOptions BridgeServerOptions() {
  service::EnvServerOptions options = TestServerOptions();
  options.server_name = "sam_robot_bridge";
  return options;
}

BridgeUnderTest StartBridge(const std::vector<std::pair<std::string, std::string>>& stations,
                            service::EnvServerOptions options, double drive_s) {
  BridgeUnderTest bridge;
  std::vector<bridge::ConfiguredStation> made;
  for (const auto& [name, room] : stations) {
    bridge::StationConfig config;
    config.name = name;
    config.room = room;
    auto station = std::make_unique<RecordingStation>(drive_s);
    bridge.stations.push_back(station.get());
    made.push_back(bridge::ConfiguredStation{config, std::move(station)});
  }
  bridge.pool = std::make_shared<bridge::StationPool>(std::move(made));
  options.service.default_env_name = stations.front().second;
  bridge.server =
      std::make_unique<service::EnvServer>(options, std::make_shared<bridge::BridgeInstanceFactory>(bridge.pool));
  return bridge;
}

StepInFlight::StepInFlight(BridgeUnderTest& bridge) : client_(ClientFor(*bridge.server)) {
  env_id_ = client_->CreateEnv({}).env_id;
  client_->Reset(env_id_);
  stepper_ = std::thread([this] { code_ = CodeOf([this] { client_->Step(env_id_, 100); }); });
  if (!bridge.stations[0]->WaitUntilDriving(10.0)) {
    Finish();
    throw std::runtime_error("StepInFlight: the robot of station 0 did not drive within 10 s");
  }
}

StepInFlight::~StepInFlight() { Finish(); }

client::RpcCode StepInFlight::Finish() {
  if (stepper_.joinable()) stepper_.join();
  return code_;
}

double SecondsBetween(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace sam::testing

// A test double of a station: its "robot" records every stop with its cause and
// time, Reset resets the mirror with seed 0 (the table as the simulation lays it), and Step
// "drives" for a set time (or until stopped, then throws sim::StepAbandonedError) before the
// mirror steps. Plus helpers to serve such stations over a real loopback server.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "robot_bridge/bridge/station.h"
#include "robot_bridge/bridge/station_pool.h"
#include "server/client/env_client.h"
#include "server/service/env_server.h"

namespace sam::testing {

// What a RecordingStation's robot did; shared, so it can outlive the station.
class RobotLog {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  void RecordStop(const std::string& cause);
  void SetDriving(bool driving);
  // The time of the first stop recorded whose cause starts with `cause_prefix`, waiting up to
  // `timeout_s` for it.
  std::optional<TimePoint> WaitForStop(const std::string& cause_prefix, double timeout_s);
  // Waits up to `timeout_s` until a Step is driving; returns whether one is.
  bool WaitUntilDriving(double timeout_s);
  std::vector<std::string> stop_causes() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::pair<std::string, TimePoint>> stops_;
  bool driving_ = false;
};

class RecordingStation final : public bridge::Station {
 public:
  RecordingStation(double drive_s, std::shared_ptr<RobotLog> log = std::make_shared<RobotLog>())
      : drive_s_(drive_s), log_(std::move(log)) {}

  void StopRobot(const std::string& cause) override { log_->RecordStop(cause); }
  const sim::Observation& Reset(sim::Environment& mirror, const bridge::StopSignal& stop) override;
  const sim::StepResult& Step(sim::Environment& mirror, int action, const bridge::StopSignal& stop) override;
  std::string CameraViewPng() const override { return "camera view of a recording station"; }

  RobotLog& log() const { return *log_; }
  std::optional<RobotLog::TimePoint> WaitForStop(const std::string& cause_prefix, double timeout_s) {
    return log_->WaitForStop(cause_prefix, timeout_s);
  }
  bool WaitUntilDriving(double timeout_s) { return log_->WaitUntilDriving(timeout_s); }
  std::vector<std::string> stop_causes() const { return log_->stop_causes(); }

 private:
  const double drive_s_;
  std::shared_ptr<RobotLog> log_;
};

struct BridgeUnderTest {
  std::vector<RecordingStation*> stations;  // owned by the pool
  std::shared_ptr<bridge::StationPool> pool;
  std::unique_ptr<service::EnvServer> server;
};

// The server options of the bridge tests: loopback, any port, 32 instances, 2 workers.
service::EnvServerOptions BridgeServerOptions();
// Serves one RecordingStation per (name, room); the default room is the first station's.
BridgeUnderTest StartBridge(const std::vector<std::pair<std::string, std::string>>& stations,
                            service::EnvServerOptions options = BridgeServerOptions(), double drive_s = 0.0);

// A Step in flight at the first station of `bridge`: an instance created and reset, and a
// thread stepping it, returned once the robot drives. Throws std::runtime_error when it does
// not drive within 10 s.
class StepInFlight {
 public:
  explicit StepInFlight(BridgeUnderTest& bridge);
  ~StepInFlight();  // Finish()
  StepInFlight(const StepInFlight&) = delete;
  StepInFlight& operator=(const StepInFlight&) = delete;

  const std::string& env_id() const { return env_id_; }
  // Waits for the Step to end; its code.
  client::RpcCode Finish();

 private:
  std::shared_ptr<client::EnvClient> client_;
  std::string env_id_;
  client::RpcCode code_ = client::RpcCode::kOk;
  std::thread stepper_;
};

// Seconds from `from` to `to`.
double SecondsBetween(std::chrono::steady_clock::time_point from, std::chrono::steady_clock::time_point to);

}  // namespace sam::testing

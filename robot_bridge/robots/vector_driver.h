// The Anki Vector over its own gRPC API (service Anki.Vector.external_interface.ExternalInterface):
// TLS pinned to the robot's certificate with the robot's name as the TLS target name,
// "authorization: Bearer <guid>" on every call, a BehaviorControl stream held for as long as the
// driver lives (control must be granted before the robot can be driven), DriveWheels for speeds.
// How the robot behaves beyond the protocol (the slow first call after a boot, control taken and
// given back, no watchdog on the wheels) is in docs/ROBOT.md, "The Vector as it really behaves".
#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "robot_bridge/robots/drive_failure_streak.h"
#include "robot_bridge/robots/robot_config.h"
#include "robot_bridge/robots/robot_driver.h"
#include "robot_bridge/robots/vector_sdk_config.h"

namespace sam::bridge {

struct VectorEndpoint {
  std::string name;         // the robot's name: the TLS target name its certificate carries
  std::string address;      // "ip:port"; the robot listens on 443
  std::string cert_pem;     // the only certificate trusted
  std::string cert_source;  // where cert_pem came from, for messages
  std::string guid;         // the client token
};

// The endpoint of an sdk_config.ini entry: its ip with `port`, its certificate file read.
// Throws ConfigError naming the certificate file when it cannot be read.
VectorEndpoint EndpointFromSdkEntry(const VectorSdkEntry& entry, int port = 443);

struct VectorDriverOptions {
  // The TLS connection, and the first call (ProtocolVersion): after a boot the robot refreshes
  // its tokens through the cloud before it answers an authenticated call, which takes seconds.
  double connect_timeout_s = 10.0;
  double control_grant_timeout_s = 10.0;
  // Each DriveWheels / StopAllMotors. Short: a stop from another thread waits for a drive call
  // in flight, and every safety stop must reach the wheels within 0.5 s.
  double call_timeout_s = 0.25;
  // DriveWheels calls that fail in a row are skipped (logged) until the first of them started
  // this long ago; the one that fails after that throws. A spike of Wi-Fi latency is not a fault.
  double drive_failure_tolerance_s = 1.0;
  // The clock of that bound, in seconds; the steady clock when empty.
  std::function<double()> now_s = {};
};

class VectorDriver : public RobotDriver {
 public:
  // Connects, checks the protocol version, opens the BehaviorControl stream, asks for control
  // (default priority) and waits for the grant. Throws RobotError naming the robot, its address
  // and what failed: no TLS connection (robot off, wrong certificate), the guid refused, no
  // answer within connect_timeout_s, no grant.
  VectorDriver(const VectorEndpoint& endpoint, const RobotLimits& limits, const VectorDriverOptions& options = {});
  // Stops the wheels, releases control and closes the stream.
  ~VectorDriver() override;

  // Set when the robot took control back (a higher-priority behavior: picked up, tilted, low
  // battery; another SDK connection) or the control stream ended; the driver then refuses to
  // drive. A grant on the open stream (the robot gives control back) clears it; the first
  // drive after that zeroes the wheels before it sends its speeds.
  std::optional<std::string> Fault() const override;

 protected:
  // Throws RobotError while faulted, when the robot answers FORBIDDEN, and when DriveWheels has
  // failed for drive_failure_tolerance_s in a row (naming the last failure).
  void SendWheelSpeeds(const WheelSpeeds& speeds) override;
  void SendStop() override;  // throws RobotError

 private:
  struct Connection;
  void AskForTheProtocolVersion(const std::string& robot);
  void ReadControlStream();
  void CloseControlStream();
  void SetFault(const std::string& fault);
  void OnControlGranted();
  double NowSeconds() const;

  const VectorEndpoint endpoint_;
  const VectorDriverOptions options_;
  std::unique_ptr<Connection> connection_;
  std::thread control_reader_;
  mutable std::mutex state_mutex_;
  std::condition_variable state_changed_;
  bool granted_ = false;
  bool closing_ = false;
  bool control_stream_ended_ = false;
  bool zero_wheels_before_driving_ = false;  // guarded by state_mutex_: control came back
  std::optional<std::string> fault_;
  DriveFailureStreak drive_failures_;  // under the RobotDriver's lock (SendWheelSpeeds only)
};

// Reads the robot's entry from config.sdk_config_path and connects to it on port 443.
std::unique_ptr<VectorDriver> ConnectVector(const RobotConfig& config);

}  // namespace sam::bridge

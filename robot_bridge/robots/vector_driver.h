// The Anki Vector over its own gRPC API (service Anki.Vector.external_interface.ExternalInterface):
// TLS pinned to the robot's certificate with the robot's name as the TLS target name,
// "authorization: Bearer <guid>" on every call, a BehaviorControl stream held for as long as the
// driver lives (control must be granted before the robot can be driven), DriveWheels for speeds.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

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
// Throws sim::ConfigError naming the certificate file when it cannot be read.
VectorEndpoint EndpointFromSdkEntry(const VectorSdkEntry& entry, int port = 443);

struct VectorDriverOptions {
  double connect_timeout_s = 10.0;
  double control_grant_timeout_s = 10.0;
  // Each DriveWheels / StopAllMotors. Short: a stop from another thread waits for a drive call
  // in flight, and every safety stop must reach the wheels within 0.5 s.
  double call_timeout_s = 0.25;
};

class VectorDriver : public RobotDriver {
 public:
  // Connects, checks the protocol version, opens the BehaviorControl stream, asks for control
  // (default priority) and waits for the grant. Throws RobotError naming the robot, its address
  // and what failed: no TLS connection (robot off, wrong certificate), the guid refused, no grant.
  VectorDriver(const VectorEndpoint& endpoint, const RobotLimits& limits, const VectorDriverOptions& options = {});
  // Stops the wheels, releases control and closes the stream.
  ~VectorDriver() override;

  // Set when the robot took control back (a higher-priority behavior, another SDK connection)
  // or the control stream ended; the driver then refuses to drive.
  std::optional<std::string> Fault() const override;

 protected:
  void SendWheelSpeeds(const WheelSpeeds& speeds) override;  // throws RobotError
  void SendStop() override;                                  // throws RobotError

 private:
  struct Connection;
  void ReadControlStream();
  void CloseControlStream();
  void SetFault(const std::string& fault);

  const VectorEndpoint endpoint_;
  const VectorDriverOptions options_;
  std::unique_ptr<Connection> connection_;
  std::thread control_reader_;
  mutable std::mutex state_mutex_;
  std::condition_variable state_changed_;
  bool granted_ = false;
  bool closing_ = false;
  std::optional<std::string> fault_;
};

// Reads the robot's entry from config.sdk_config_path and connects to it on port 443.
std::unique_ptr<VectorDriver> ConnectVector(const RobotConfig& config);

}  // namespace sam::bridge

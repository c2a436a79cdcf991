// An in-process stand-in for the robot's ExternalInterface service (its gateway), built from the
// same proto subset, serving TLS on loopback. Besides the protocol it behaves as the real robot
// does where the difference matters to a driver (docs/ROBOT.md, "The Vector as it really
// behaves"): the first authenticated call waits for a token refresh, the control stream carries
// keep-alive pings and ends when the client closes its writes, control is taken away and granted
// again, and wheel commands are dropped without an error while control is lost. Wheel commands
// can fail or answer late (Wi-Fi), and those that get through can drive a simulated robot.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "tests/robot_bridge/robots/self_signed_certificate.h"
#include "vector_external_interface.grpc.pb.h"

namespace sam::bridge::testing {

namespace vector_api = Anki::Vector::external_interface;

struct FakeVectorBehaviour {
  bool grants_control = true;
  // The first authenticated call, and every one that comes before its answer, waits this long:
  // the gateway refreshing its tokens through the cloud after a boot.
  double first_call_delay_s = 0.0;
  // A KeepAlivePing on the open control stream this often; 0: none.
  double keep_alive_period_s = 0.02;
  // Gets the wheel speeds (m/s) of every DriveWheels that is not dropped, and zeros for StopAllMotors.
  std::function<void(double left_m_per_s, double right_m_per_s)> wheels = {};
};

class FakeVectorServer final : public vector_api::ExternalInterface::Service {
 public:
  FakeVectorServer(const CertificateAndKey& tls, std::string guid, FakeVectorBehaviour behaviour = {});
  ~FakeVectorServer() override;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  int port() const { return port_; }

  struct Record {
    std::vector<vector_api::DriveWheelsRequest> drives;          // those that reached the wheels
    std::vector<vector_api::DriveWheelsRequest> dropped_drives;  // sent while control was lost
    int stop_all_motors = 0;
    std::vector<vector_api::ControlRequest::Priority> control_requests;
    int control_releases = 0;
    int unauthenticated_calls = 0;
    int authenticated_calls = 0;
    int keep_alives_sent = 0;
    int grants_sent = 0;
    bool control_stream_open = false;
    bool control_stream_ended_by_client_writes_done = false;
  };
  Record record() const;
  // Waits until `done(record)` holds, at most `timeout_s`; returns whether it held.
  bool WaitFor(const std::function<bool(const Record&)>& done, double timeout_s = 5.0) const;
  // Sends control_lost_event on the open control stream; the robot's own behavior stops the
  // wheels, and wheel commands are dropped from now on.
  void LoseControl();
  // Sends control_granted_response on the open control stream, as the robot does when the
  // behavior that took control ends; wheel commands reach the wheels again.
  void GrantControlAgain();
  // The next `count` DriveWheels calls answer `code` at once (the link is down).
  void FailNextDrives(int count, grpc::StatusCode code = grpc::StatusCode::UNAVAILABLE);
  // The next `count` DriveWheels calls answer after `delay_s` (a Wi-Fi latency spike).
  void DelayNextDrives(int count, double delay_s);

  grpc::Status ProtocolVersion(grpc::ServerContext* context, const vector_api::ProtocolVersionRequest* request,
                               vector_api::ProtocolVersionResponse* response) override;
  grpc::Status BehaviorControl(grpc::ServerContext* context,
                               grpc::ServerReaderWriter<vector_api::BehaviorControlResponse,
                                                        vector_api::BehaviorControlRequest>* stream) override;
  grpc::Status DriveWheels(grpc::ServerContext* context, const vector_api::DriveWheelsRequest* request,
                           vector_api::DriveWheelsResponse* response) override;
  grpc::Status StopAllMotors(grpc::ServerContext* context, const vector_api::StopAllMotorsRequest* request,
                             vector_api::StopAllMotorsResponse* response) override;

 private:
  // Checks the bearer token; an authorized call then waits for the token refresh, if one is due.
  bool Authorized(const grpc::ServerContext* context);
  void SendOnControlStream(const vector_api::BehaviorControlResponse& response, const char* what);  // mutex_ held
  void SendKeepAlives(const bool& stream_done);

  const std::string guid_;
  const FakeVectorBehaviour behaviour_;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Record record_;
  grpc::ServerReaderWriter<vector_api::BehaviorControlResponse, vector_api::BehaviorControlRequest>* control_ = nullptr;
  bool control_lost_ = false;
  bool shutting_down_ = false;
  std::optional<std::chrono::steady_clock::time_point> tokens_refreshed_at_;
  int drives_to_fail_ = 0;
  grpc::StatusCode drive_failure_code_ = grpc::StatusCode::UNAVAILABLE;
  int drives_to_delay_ = 0;
  double drive_delay_s_ = 0.0;
};

}  // namespace sam::bridge::testing

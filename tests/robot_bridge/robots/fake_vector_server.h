// An in-process stand-in for the robot's ExternalInterface service, built from the same proto
// subset, serving TLS on loopback: checks the bearer token on every call, answers control
// requests (or not), records the wheel commands, and can take control away.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "tests/robot_bridge/robots/self_signed_certificate.h"
#include "vector_external_interface.grpc.pb.h"

namespace sam::bridge::testing {

namespace vector_api = Anki::Vector::external_interface;

class FakeVectorServer final : public vector_api::ExternalInterface::Service {
 public:
  FakeVectorServer(const CertificateAndKey& tls, std::string guid, bool grants_control = true);
  ~FakeVectorServer() override;

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

  struct Record {
    std::vector<vector_api::DriveWheelsRequest> drives;
    int stop_all_motors = 0;
    std::vector<vector_api::ControlRequest::Priority> control_requests;
    int control_releases = 0;
    int unauthenticated_calls = 0;
    bool control_stream_open = false;
  };
  Record record() const;
  // Waits until `done(record)` holds, at most `timeout_s`; returns whether it held.
  bool WaitFor(const std::function<bool(const Record&)>& done, double timeout_s = 5.0) const;
  // Sends control_lost_event on the open control stream.
  void LoseControl();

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
  bool Authorized(const grpc::ServerContext* context);

  const std::string guid_;
  const bool grants_control_;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Record record_;
  grpc::ServerReaderWriter<vector_api::BehaviorControlResponse, vector_api::BehaviorControlRequest>* control_ = nullptr;
};

}  // namespace sam::bridge::testing

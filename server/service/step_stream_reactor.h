// One StepStream call (callback API): reads a StepRequest, steps the instance on its worker,
// writes the StepResponse, and reads the next; it holds no thread while the client is silent.
// A message that does not parse as a StepRequest ends the stream with INVALID_ARGUMENT (the raw
// bytes are parsed here, so a bad message cannot look like the client's half-close). A client
// that goes away stops the instance the stream drives (HostedInstance::Stop).
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "sam/v1/environment.pb.h"

namespace sam::service {

class EnvironmentService;

class StepStreamReactor final : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  StepStreamReactor(EnvironmentService& service, grpc::CallbackServerContext* context);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  void StepParsed();
  void End(const grpc::Status& status);

  EnvironmentService& service_;
  grpc::CallbackServerContext* context_;
  std::string peer_;
  std::string caller_;        // token name
  bool counted_ = false;      // holds one of --max-streams
  std::mutex bound_mutex_;    // OnCancel may run beside the other reactions
  std::string bound_env_id_;  // the instance this stream drives (its first request's)
  std::uint64_t messages_ = 0;
  grpc::ByteBuffer request_bytes_;
  grpc::ByteBuffer response_bytes_;
  v1::StepRequest request_;
  v1::StepResponse response_;
};

}  // namespace sam::service

#include "tests/robot_bridge/robots/fake_vector_server.h"

#include <chrono>
#include <stdexcept>

namespace sam::bridge::testing {

FakeVectorServer::FakeVectorServer(const CertificateAndKey& tls, std::string guid, bool grants_control)
    : guid_(std::move(guid)), grants_control_(grants_control) {
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({tls.key_pem, tls.cert_pem});
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::SslServerCredentials(options), &port_);
  builder.RegisterService(this);
  server_ = builder.BuildAndStart();
  if (server_ == nullptr || port_ == 0) throw std::runtime_error("the fake Vector server could not start");
}

FakeVectorServer::~FakeVectorServer() { server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1)); }

FakeVectorServer::Record FakeVectorServer::record() const {
  std::lock_guard lock(mutex_);
  return record_;
}

bool FakeVectorServer::WaitFor(const std::function<bool(const Record&)>& done, double timeout_s) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return done(record_); });
}

void FakeVectorServer::LoseControl() {
  std::lock_guard lock(mutex_);
  if (control_ == nullptr) throw std::logic_error("LoseControl: no control stream is open");
  vector_api::BehaviorControlResponse lost;
  lost.mutable_control_lost_event();
  control_->Write(lost);
}

bool FakeVectorServer::Authorized(const grpc::ServerContext* context) {
  const auto& metadata = context->client_metadata();
  const auto found = metadata.find("authorization");
  const bool ok =
      found != metadata.end() && std::string(found->second.data(), found->second.size()) == "Bearer " + guid_;
  if (!ok) {
    std::lock_guard lock(mutex_);
    ++record_.unauthenticated_calls;
    changed_.notify_all();
  }
  return ok;
}

grpc::Status FakeVectorServer::ProtocolVersion(grpc::ServerContext* context, const vector_api::ProtocolVersionRequest*,
                                               vector_api::ProtocolVersionResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  response->set_result(vector_api::ProtocolVersionResponse::SUCCESS);
  response->set_host_version(5);
  return grpc::Status::OK;
}

grpc::Status FakeVectorServer::BehaviorControl(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<vector_api::BehaviorControlResponse, vector_api::BehaviorControlRequest>* stream) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  {
    std::lock_guard lock(mutex_);
    control_ = stream;
    record_.control_stream_open = true;
    changed_.notify_all();
  }
  vector_api::BehaviorControlRequest request;
  while (stream->Read(&request)) {
    std::lock_guard lock(mutex_);
    if (request.has_control_request()) {
      record_.control_requests.push_back(request.control_request().priority());
      if (grants_control_) {
        vector_api::BehaviorControlResponse granted;
        granted.mutable_control_granted_response();
        stream->Write(granted);
      }
    } else if (request.has_control_release()) {
      ++record_.control_releases;
    }
    changed_.notify_all();
  }
  std::lock_guard lock(mutex_);
  control_ = nullptr;
  record_.control_stream_open = false;
  changed_.notify_all();
  return grpc::Status::OK;
}

grpc::Status FakeVectorServer::DriveWheels(grpc::ServerContext* context, const vector_api::DriveWheelsRequest* request,
                                           vector_api::DriveWheelsResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  std::lock_guard lock(mutex_);
  record_.drives.push_back(*request);
  response->mutable_status()->set_code(vector_api::ResponseStatus::RESPONSE_RECEIVED);
  changed_.notify_all();
  return grpc::Status::OK;
}

grpc::Status FakeVectorServer::StopAllMotors(grpc::ServerContext* context, const vector_api::StopAllMotorsRequest*,
                                             vector_api::StopAllMotorsResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  std::lock_guard lock(mutex_);
  ++record_.stop_all_motors;
  response->mutable_status()->set_code(vector_api::ResponseStatus::RESPONSE_RECEIVED);
  changed_.notify_all();
  return grpc::Status::OK;
}

}  // namespace sam::bridge::testing

#include "tests/robot_bridge/robots/fake_vector_server.h"

#include <stdexcept>
#include <thread>

namespace sam::bridge::testing {

namespace {

std::chrono::steady_clock::duration Duration(double seconds) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

FakeVectorServer::FakeVectorServer(const CertificateAndKey& tls, std::string guid, FakeVectorBehaviour behaviour)
    : guid_(std::move(guid)), behaviour_(std::move(behaviour)) {
  grpc::SslServerCredentialsOptions options;
  options.pem_key_cert_pairs.push_back({tls.key_pem, tls.cert_pem});
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::SslServerCredentials(options), &port_);
  builder.RegisterService(this);
  server_ = builder.BuildAndStart();
  if (server_ == nullptr || port_ == 0) throw std::runtime_error("the fake Vector server could not start");
}

FakeVectorServer::~FakeVectorServer() {
  {
    std::lock_guard lock(mutex_);
    shutting_down_ = true;
    changed_.notify_all();
  }
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
}

FakeVectorServer::Record FakeVectorServer::record() const {
  std::lock_guard lock(mutex_);
  return record_;
}

bool FakeVectorServer::WaitFor(const std::function<bool(const Record&)>& done, double timeout_s) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return done(record_); });
}

void FakeVectorServer::SendOnControlStream(const vector_api::BehaviorControlResponse& response, const char* what) {
  if (control_ == nullptr) throw std::logic_error(std::string(what) + ": no control stream is open");
  control_->Write(response);
}

void FakeVectorServer::LoseControl() {
  std::lock_guard lock(mutex_);
  vector_api::BehaviorControlResponse lost;
  lost.mutable_control_lost_event();
  SendOnControlStream(lost, "LoseControl");
  control_lost_ = true;
  // The behavior that took control has the motors now: it holds the wheels.
  if (behaviour_.wheels) behaviour_.wheels(0.0, 0.0);
}

void FakeVectorServer::GrantControlAgain() {
  std::lock_guard lock(mutex_);
  vector_api::BehaviorControlResponse granted;
  granted.mutable_control_granted_response();
  control_lost_ = false;
  SendOnControlStream(granted, "GrantControlAgain");
  ++record_.grants_sent;
  changed_.notify_all();
}

void FakeVectorServer::FailNextDrives(int count, grpc::StatusCode code) {
  std::lock_guard lock(mutex_);
  drives_to_fail_ = count;
  drive_failure_code_ = code;
}

void FakeVectorServer::DelayNextDrives(int count, double delay_s) {
  std::lock_guard lock(mutex_);
  drives_to_delay_ = count;
  drive_delay_s_ = delay_s;
}

bool FakeVectorServer::Authorized(const grpc::ServerContext* context) {
  const auto& metadata = context->client_metadata();
  const auto found = metadata.find("authorization");
  const bool ok =
      found != metadata.end() && std::string(found->second.data(), found->second.size()) == "Bearer " + guid_;
  std::unique_lock lock(mutex_);
  if (!ok) {
    ++record_.unauthenticated_calls;
    changed_.notify_all();
    return false;
  }
  ++record_.authenticated_calls;
  if (!tokens_refreshed_at_)
    tokens_refreshed_at_ = std::chrono::steady_clock::now() + Duration(behaviour_.first_call_delay_s);
  changed_.wait_until(lock, *tokens_refreshed_at_, [this] { return shutting_down_; });
  return true;
}

grpc::Status FakeVectorServer::ProtocolVersion(grpc::ServerContext* context, const vector_api::ProtocolVersionRequest*,
                                               vector_api::ProtocolVersionResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  response->set_result(vector_api::ProtocolVersionResponse::SUCCESS);
  response->set_host_version(5);
  return grpc::Status::OK;
}

void FakeVectorServer::SendKeepAlives(const bool& stream_done) {
  std::unique_lock lock(mutex_);
  const auto period = Duration(behaviour_.keep_alive_period_s);
  while (!changed_.wait_for(lock, period, [&] { return stream_done || shutting_down_; })) {
    vector_api::BehaviorControlResponse ping;
    ping.mutable_keep_alive();
    control_->Write(ping);
    ++record_.keep_alives_sent;
    changed_.notify_all();
  }
}

grpc::Status FakeVectorServer::BehaviorControl(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<vector_api::BehaviorControlResponse, vector_api::BehaviorControlRequest>* stream) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  bool stream_done = false;  // guarded by mutex_
  {
    std::lock_guard lock(mutex_);
    control_ = stream;
    control_lost_ = false;
    record_.control_stream_open = true;
    changed_.notify_all();
  }
  std::thread keep_alives;
  if (behaviour_.keep_alive_period_s > 0) keep_alives = std::thread([&] { SendKeepAlives(stream_done); });
  vector_api::BehaviorControlRequest request;
  while (stream->Read(&request)) {
    std::lock_guard lock(mutex_);
    if (request.has_control_request()) {
      record_.control_requests.push_back(request.control_request().priority());
      if (behaviour_.grants_control) {
        vector_api::BehaviorControlResponse granted;
        granted.mutable_control_granted_response();
        stream->Write(granted);
        ++record_.grants_sent;
      }
    } else if (request.has_control_release()) {
      ++record_.control_releases;
    }
    changed_.notify_all();
  }
  // Read ends when the client closed its writes (the stream then ends, as the robot's does) or
  // when the call was cancelled.
  {
    std::lock_guard lock(mutex_);
    stream_done = true;
    changed_.notify_all();
  }
  if (keep_alives.joinable()) keep_alives.join();
  std::lock_guard lock(mutex_);
  control_ = nullptr;
  record_.control_stream_open = false;
  record_.control_stream_ended_by_client_writes_done = !context->IsCancelled();
  changed_.notify_all();
  return grpc::Status::OK;
}

grpc::Status FakeVectorServer::DriveWheels(grpc::ServerContext* context, const vector_api::DriveWheelsRequest* request,
                                           vector_api::DriveWheelsResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  std::unique_lock lock(mutex_);
  if (drives_to_fail_ > 0) {
    --drives_to_fail_;
    return {drive_failure_code_, "the fake Vector fails this DriveWheels"};
  }
  if (drives_to_delay_ > 0) {
    --drives_to_delay_;
    changed_.wait_for(lock, std::chrono::duration<double>(drive_delay_s_), [this] { return shutting_down_; });
  }
  response->mutable_status()->set_code(vector_api::ResponseStatus::RESPONSE_RECEIVED);
  if (control_lost_) {
    record_.dropped_drives.push_back(*request);
  } else {
    record_.drives.push_back(*request);
    if (behaviour_.wheels) behaviour_.wheels(request->left_wheel_mmps() / 1000.0, request->right_wheel_mmps() / 1000.0);
  }
  changed_.notify_all();
  return grpc::Status::OK;
}

grpc::Status FakeVectorServer::StopAllMotors(grpc::ServerContext* context, const vector_api::StopAllMotorsRequest*,
                                             vector_api::StopAllMotorsResponse* response) {
  if (!Authorized(context)) return {grpc::StatusCode::UNAUTHENTICATED, "bad token"};
  std::lock_guard lock(mutex_);
  ++record_.stop_all_motors;
  if (!control_lost_ && behaviour_.wheels) behaviour_.wheels(0.0, 0.0);
  response->mutable_status()->set_code(vector_api::ResponseStatus::RESPONSE_RECEIVED);
  changed_.notify_all();
  return grpc::Status::OK;
}

}  // namespace sam::bridge::testing

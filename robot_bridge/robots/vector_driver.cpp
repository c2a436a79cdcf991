#include "robot_bridge/robots/vector_driver.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"
#include "server/tls/openssl_lifetime.h"
#include "vector_external_interface.grpc.pb.h"

namespace sam::bridge {

namespace vector = Anki::Vector::external_interface;

namespace {

// The protocol version this driver speaks; the robot must support at least version 0, as the
// SDK asks.
constexpr std::int64_t kClientProtocolVersion = 5;
constexpr std::int64_t kMinHostProtocolVersion = 0;

std::chrono::system_clock::time_point DeadlineAfter(double seconds) {
  return std::chrono::system_clock::now() + std::chrono::microseconds(static_cast<std::int64_t>(seconds * 1e6));
}

std::string StatusText(const grpc::Status& status) {
  return "gRPC status " + std::to_string(status.error_code()) + " (" + status.error_message() + ")";
}

std::string Seconds(double seconds) { return sim::FormatDoubleText(seconds) + " s"; }

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

grpc::Status CallDriveWheels(vector::ExternalInterface::Stub& stub, const WheelSpeeds& speeds, float accel_mmps2,
                             double timeout_s, vector::DriveWheelsResponse& response) {
  vector::DriveWheelsRequest request;
  request.set_left_wheel_mmps(static_cast<float>(speeds.left_m_per_s * 1000.0));
  request.set_right_wheel_mmps(static_cast<float>(speeds.right_m_per_s * 1000.0));
  request.set_left_wheel_mmps2(accel_mmps2);
  request.set_right_wheel_mmps2(accel_mmps2);
  grpc::ClientContext context;
  context.set_deadline(DeadlineAfter(timeout_s));
  return stub.DriveWheels(&context, request, &response);
}

}  // namespace

VectorEndpoint EndpointFromSdkEntry(const VectorSdkEntry& entry, int port) {
  std::ifstream file(entry.cert_path);
  if (!file) {
    throw ConfigError("cannot read the certificate of Vector '" + entry.name + "' at " + entry.cert_path.string() +
                      " (the cert field of its sdk_config.ini entry [" + entry.serial + "])");
  }
  std::ostringstream pem;
  pem << file.rdbuf();
  return {entry.name, entry.ip + ":" + std::to_string(port), pem.str(), entry.cert_path.string(), entry.guid};
}

struct VectorDriver::Connection {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<vector::ExternalInterface::Stub> stub;
  grpc::ClientContext control_context;
  std::mutex control_write_mutex;
  std::unique_ptr<grpc::ClientReaderWriter<vector::BehaviorControlRequest, vector::BehaviorControlResponse>> control;
  bool control_finished = false;  // guarded by control_write_mutex: no writes after Finish
};

VectorDriver::VectorDriver(const VectorEndpoint& endpoint, const RobotLimits& limits,
                           const VectorDriverOptions& options)
    : RobotDriver(endpoint.name, limits),
      endpoint_(endpoint),
      options_(options),
      connection_(std::make_unique<Connection>()),
      drive_failures_(options.drive_failure_tolerance_s) {
  const std::string robot = "Vector '" + endpoint_.name + "' at " + endpoint_.address;
  sam::tls::InitialiseOpenSslWithoutExitCleanup();
  grpc::SslCredentialsOptions tls;
  tls.pem_root_certs = endpoint_.cert_pem;
  const auto credentials =
      grpc::CompositeChannelCredentials(grpc::SslCredentials(tls), grpc::AccessTokenCredentials(endpoint_.guid));
  grpc::ChannelArguments arguments;
  arguments.SetSslTargetNameOverride(endpoint_.name);
  connection_->channel = grpc::CreateCustomChannel(endpoint_.address, credentials, arguments);
  if (!connection_->channel->WaitForConnected(DeadlineAfter(options_.connect_timeout_s))) {
    throw RobotError("no TLS connection to " + robot + " within " + std::to_string(options_.connect_timeout_s) +
                     " s: is the robot on and on this network, and is " + endpoint_.cert_source +
                     " its certificate (made for the name " + endpoint_.name + ")?");
  }
  connection_->stub = vector::ExternalInterface::NewStub(connection_->channel);
  AskForTheProtocolVersion(robot);

  connection_->control = connection_->stub->BehaviorControl(&connection_->control_context);
  vector::BehaviorControlRequest request;
  request.mutable_control_request()->set_priority(vector::ControlRequest::DEFAULT);
  spdlog::info("robot '{}': asking for behavior control, waiting up to {} (control_grant_timeout_s)", endpoint_.name,
               Seconds(options_.control_grant_timeout_s));
  if (!connection_->control->Write(request)) {
    CloseControlStream();
    throw RobotError(robot + ": the BehaviorControl stream closed before control could be requested");
  }
  control_reader_ = std::thread([this] { ReadControlStream(); });

  std::unique_lock lock(state_mutex_);
  const bool answered = state_changed_.wait_for(lock, std::chrono::duration<double>(options_.control_grant_timeout_s),
                                                [this] { return granted_ || fault_.has_value(); });
  if (!granted_) {
    const std::string why = fault_ ? *fault_ : "no answer";
    lock.unlock();
    CloseControlStream();
    throw RobotError(
        robot + " did not grant behavior control " +
        (answered ? "(" + why + ")" : "within " + std::to_string(options_.control_grant_timeout_s) + " s") +
        ": is another SDK program holding it?");
  }
  spdlog::info("robot '{}': connected to {} and holding behavior control", endpoint_.name, endpoint_.address);
}

VectorDriver::~VectorDriver() {
  Stop("the Vector driver is closing");
  CloseControlStream();
}

void VectorDriver::AskForTheProtocolVersion(const std::string& robot) {
  // The robot's first authenticated answer after a boot waits for its token refresh through the
  // cloud; the SDK waits for it without a deadline, this driver up to connect_timeout_s.
  spdlog::info(
      "robot '{}': asking for its protocol version, waiting up to {} (connect_timeout_s; a robot that has "
      "just booted refreshes its tokens before it answers)",
      endpoint_.name, Seconds(options_.connect_timeout_s));
  vector::ProtocolVersionRequest version_request;
  version_request.set_client_version(kClientProtocolVersion);
  version_request.set_min_host_version(kMinHostProtocolVersion);
  vector::ProtocolVersionResponse version;
  grpc::ClientContext version_context;
  version_context.set_deadline(DeadlineAfter(options_.connect_timeout_s));
  const double asked_s = SteadySeconds();
  const grpc::Status version_status = connection_->stub->ProtocolVersion(&version_context, version_request, &version);
  const double waited_s = SteadySeconds() - asked_s;
  if (version_status.error_code() == grpc::StatusCode::UNAUTHENTICATED ||
      version_status.error_code() == grpc::StatusCode::PERMISSION_DENIED) {
    throw RobotError(robot + " refused the guid of its sdk_config.ini entry: " + StatusText(version_status) +
                     "; run `python3 -m anki_vector.configure` again for a new one");
  }
  if (version_status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    throw RobotError(robot + " did not answer ProtocolVersion within " + Seconds(options_.connect_timeout_s) +
                     " (connect_timeout_s): a robot that has just booted refreshes its tokens through the cloud "
                     "first, which needs its Wi-Fi and internet; " +
                     StatusText(version_status));
  }
  if (!version_status.ok()) throw RobotError(robot + ": ProtocolVersion failed: " + StatusText(version_status));
  if (version.result() != vector::ProtocolVersionResponse::SUCCESS ||
      version.host_version() < kMinHostProtocolVersion) {
    throw RobotError(robot + " does not support protocol version " + std::to_string(kClientProtocolVersion) +
                     " (it speaks version " + std::to_string(version.host_version()) + ")");
  }
  spdlog::info("robot '{}': protocol version {} answered after {:.2f} s", endpoint_.name, version.host_version(),
               waited_s);
}

void VectorDriver::ReadControlStream() {
  vector::BehaviorControlResponse response;
  while (connection_->control->Read(&response)) {
    switch (response.response_type_case()) {
      case vector::BehaviorControlResponse::kControlGrantedResponse: OnControlGranted(); break;
      case vector::BehaviorControlResponse::kControlLostEvent:
        SetFault(
            "the robot took behavior control back (a behavior of higher priority: picked up, tilted, "
            "low battery)");
        break;
      case vector::BehaviorControlResponse::kReservedControlLostEvent:
        SetFault("behavior control was taken by another connection");
        break;
      default:  // keep-alive pings and what this subset does not know
        break;
    }
  }
  grpc::Status status;
  {
    std::lock_guard lock(connection_->control_write_mutex);
    status = connection_->control->Finish();
    connection_->control_finished = true;
  }
  bool closing = false;
  {
    std::lock_guard lock(state_mutex_);
    closing = closing_;
    control_stream_ended_ = true;
    state_changed_.notify_all();
  }
  if (!closing) SetFault("the BehaviorControl stream ended: " + StatusText(status));
}

void VectorDriver::OnControlGranted() {
  std::lock_guard lock(state_mutex_);
  if (fault_ && !control_stream_ended_) {
    // When the robot's own behavior ends, the engine activates the SDK's again and grants anew.
    spdlog::info(
        "robot '{}': behavior control granted again; cleared the fault ({}); the wheels are zeroed before "
        "the next drive",
        endpoint_.name, *fault_);
    fault_.reset();
    zero_wheels_before_driving_ = true;
  }
  granted_ = true;
  state_changed_.notify_all();
}

void VectorDriver::SetFault(const std::string& fault) {
  std::lock_guard lock(state_mutex_);
  if (!fault_) spdlog::warn("robot '{}': lost control: {}", endpoint_.name, fault);
  fault_ = fault;
  granted_ = false;
  state_changed_.notify_all();
}

void VectorDriver::CloseControlStream() {
  {
    std::lock_guard lock(state_mutex_);
    if (closing_) return;
    closing_ = true;
  }
  if (control_reader_.joinable()) {
    {
      std::lock_guard lock(connection_->control_write_mutex);
      if (!connection_->control_finished) {
        vector::BehaviorControlRequest release;
        release.mutable_control_release();
        connection_->control->Write(release);
        connection_->control->WritesDone();
      }
    }
    // The robot ends the stream once the client has closed its writes; a robot out of reach
    // does not, and the cancel ends the reader's Read.
    {
      std::unique_lock lock(state_mutex_);
      state_changed_.wait_for(lock, std::chrono::duration<double>(options_.call_timeout_s),
                              [this] { return control_stream_ended_; });
    }
    connection_->control_context.TryCancel();
    control_reader_.join();
  } else {
    connection_->control_context.TryCancel();
    connection_->control->Finish();
  }
}

std::optional<std::string> VectorDriver::Fault() const {
  std::lock_guard lock(state_mutex_);
  return fault_;
}

double VectorDriver::NowSeconds() const { return options_.now_s ? options_.now_s() : SteadySeconds(); }

void VectorDriver::SendWheelSpeeds(const WheelSpeeds& speeds) {
  bool zero_first = false;
  {
    std::lock_guard lock(state_mutex_);
    if (fault_) throw RobotError("robot '" + endpoint_.name + "' cannot be driven: " + *fault_);
    zero_first = zero_wheels_before_driving_;
    zero_wheels_before_driving_ = false;
  }
  const float accel_mmps2 = static_cast<float>(limits().max_wheel_acceleration_m_per_s2 * 1000.0);
  const double started_s = NowSeconds();
  vector::DriveWheelsResponse response;
  grpc::Status status;
  if (zero_first) {
    // The robot's own behavior drove the wheels while it had control: they start from rest.
    status = CallDriveWheels(*connection_->stub, WheelSpeeds{}, accel_mmps2, options_.call_timeout_s, response);
    if (!status.ok()) {
      std::lock_guard lock(state_mutex_);
      zero_wheels_before_driving_ = true;
    }
  }
  if (status.ok()) status = CallDriveWheels(*connection_->stub, speeds, accel_mmps2, options_.call_timeout_s, response);
  if (!status.ok()) {
    const double now_s = NowSeconds();
    if (drive_failures_.RecordFailure(started_s, now_s)) {
      if (drive_failures_.failures() == 1) {
        spdlog::warn(
            "robot '{}': DriveWheels failed ({}); skipped, the wheels keep their last command while the "
            "failures in a row last under {} (drive_failure_tolerance_s)",
            endpoint_.name, StatusText(status), Seconds(drive_failures_.tolerance_s()));
      }
      return;
    }
    const double failing_s = drive_failures_.duration_s(now_s);
    const int failures = drive_failures_.End();
    throw RobotError("robot '" + endpoint_.name + "': DriveWheels has failed for " + Seconds(failing_s) + ", " +
                     std::to_string(failures) + " calls in a row (drive_failure_tolerance_s " +
                     Seconds(drive_failures_.tolerance_s()) + "), the last with " + StatusText(status) +
                     ": is the robot on and within Wi-Fi range?");
  }
  if (drive_failures_.failures() > 0) {
    const double failing_s = drive_failures_.duration_s(NowSeconds());
    const int failures = drive_failures_.End();
    spdlog::info("robot '{}': DriveWheels answers again after {} failed call{} over {:.2f} s", endpoint_.name, failures,
                 failures == 1 ? "" : "s", failing_s);
  }
  if (response.status().code() == vector::ResponseStatus::FORBIDDEN) {
    throw RobotError("robot '" + endpoint_.name + "' refused DriveWheels (FORBIDDEN): behavior control is not held");
  }
}

void VectorDriver::SendStop() {
  // Zero speeds first, then StopAllMotors: either alone stops the wheels, so one failing is not
  // yet a stop that did not happen.
  vector::DriveWheelsRequest zero;
  vector::DriveWheelsResponse drive_response;
  grpc::ClientContext drive_context;
  drive_context.set_deadline(DeadlineAfter(options_.call_timeout_s));
  const grpc::Status drive = connection_->stub->DriveWheels(&drive_context, zero, &drive_response);
  vector::StopAllMotorsResponse stop_response;
  grpc::ClientContext stop_context;
  stop_context.set_deadline(DeadlineAfter(options_.call_timeout_s));
  const grpc::Status stop =
      connection_->stub->StopAllMotors(&stop_context, vector::StopAllMotorsRequest(), &stop_response);
  if (!drive.ok() && !stop.ok()) {
    throw RobotError("robot '" + endpoint_.name + "': DriveWheels(0, 0) failed with " + StatusText(drive) +
                     " and StopAllMotors with " + StatusText(stop));
  }
}

std::unique_ptr<VectorDriver> ConnectVector(const RobotConfig& config) {
  const VectorSdkEntry entry = LoadVectorSdkEntry(config.sdk_config_path, config.name);
  VectorDriverOptions options;
  options.connect_timeout_s = config.connect_timeout_s;
  options.control_grant_timeout_s = config.control_grant_timeout_s;
  options.drive_failure_tolerance_s = config.drive_failure_tolerance_s;
  return std::make_unique<VectorDriver>(EndpointFromSdkEntry(entry, config.port), config.limits, options);
}

}  // namespace sam::bridge

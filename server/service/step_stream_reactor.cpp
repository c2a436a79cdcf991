#include "server/service/step_stream_reactor.h"

#include <grpcpp/support/proto_buffer_reader.h>
#include <grpcpp/support/proto_buffer_writer.h>

#include "server/service/environment_service.h"
#include "server/service/service_errors.h"
#include "server/service/status_from_exception.h"
#include "server/sim/text_values.h"

namespace sam::service {

StepStreamReactor::StepStreamReactor(EnvironmentService& service, grpc::CallbackServerContext* context)
    : service_(service), context_(context), peer_(context->peer()) {
  try {
    caller_ = service_.Authenticate(*context_);
    service_.OpenStream();
    counted_ = true;
  } catch (...) {
    End(StatusFromCurrentException());
    return;
  }
  StartRead(&request_bytes_);
}

void StepStreamReactor::OnReadDone(bool ok) {
  if (!ok) {  // the client half-closed, or the call ended
    Finish(grpc::Status::OK);
    return;
  }
  ++messages_;
  grpc::Status parsed = grpc::GenericDeserialize<grpc::ProtoBufferReader, v1::StepRequest>(&request_bytes_, &request_);
  if (!parsed.ok()) {
    End({grpc::StatusCode::INVALID_ARGUMENT, "StepStream: message " + std::to_string(messages_) +
                                                 " does not parse as a sam.v1.StepRequest; the stream is ended"});
    return;
  }
  std::unique_lock bound_lock(bound_mutex_);
  if (bound_env_id_.empty()) {
    bound_env_id_ = request_.env_id();
  } else if (request_.env_id() != bound_env_id_) {
    bound_lock.unlock();
    End({grpc::StatusCode::INVALID_ARGUMENT, "StepStream drives one instance: this stream is bound to env_id '" +
                                                 bound_env_id_ + "' but a request names '" +
                                                 sim::ExcerptForMessage(request_.env_id()) + "'"});
    return;
  }
  bound_lock.unlock();
  StepParsed();
}

void StepStreamReactor::StepParsed() {
  response_.Clear();
  service_.StepAsync(request_, caller_, &response_, [this](const grpc::Status& status) {
    if (!status.ok()) {
      End(status);
      return;
    }
    bool own_buffer = false;
    response_bytes_.Clear();  // the previous response went out (OnWriteDone) before this step ran
    const grpc::Status serialized =
        grpc::GenericSerialize<grpc::ProtoBufferWriter, v1::StepResponse>(response_, &response_bytes_, &own_buffer);
    if (!serialized.ok()) {
      End({grpc::StatusCode::INTERNAL, "StepStream: cannot serialise a response: " + serialized.error_message()});
      return;
    }
    StartWrite(&response_bytes_);
  });
}

void StepStreamReactor::OnWriteDone(bool ok) {
  if (!ok) {  // the client went away
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "StepStream: the client went away"));
    return;
  }
  StartRead(&request_bytes_);
}

void StepStreamReactor::End(const grpc::Status& status) { Finish(service_.Failed("StepStream", peer_, status)); }

void StepStreamReactor::OnCancel() {
  std::string env_id;
  {
    std::lock_guard lock(bound_mutex_);
    env_id = bound_env_id_;
  }
  if (!env_id.empty()) service_.StopForCaller(env_id, caller_, "client gone mid-StepStream (" + peer_ + ")");
}

void StepStreamReactor::OnDone() {
  if (counted_) service_.CloseStream();
  delete this;
}

}  // namespace sam::service

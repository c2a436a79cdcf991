// The error policy of the gRPC layer: every exception a handler can meet becomes one status
// code, with the exception's message (which names the offending value and what is allowed).
#pragma once

#include <grpcpp/support/status.h>

#include <exception>

namespace sam::service {

//   UnknownEnvError                            -> NOT_FOUND
//   sim::InvalidActionError, sim::ConfigError,
//   BadRequestError                            -> INVALID_ARGUMENT
//   sim::EpisodeStateError                     -> FAILED_PRECONDITION
//   UnauthenticatedError                       -> UNAUTHENTICATED
//   PermissionError                            -> PERMISSION_DENIED
//   ClientGoneError                            -> CANCELLED
//   CapacityError                              -> RESOURCE_EXHAUSTED
//   ShuttingDownError, sim::StepAbandonedError -> UNAVAILABLE
//   anything else                              -> INTERNAL
// Call from inside a catch block.
grpc::Status StatusFromCurrentException();
grpc::Status StatusFromException(const std::exception_ptr& error);

}  // namespace sam::service

// Errors raised by the service layer itself; status_from_exception.h maps them (and the
// simulation's errors) to gRPC status codes.
#pragma once

#include <stdexcept>

namespace sam::service {

// An env_id the server does not host (never created, closed, or closed for idleness).
class UnknownEnvError : public std::out_of_range {
 public:
  using std::out_of_range::out_of_range;
};

// The call has no token, or one the server does not know.
class UnauthenticatedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The call's token is not the one that created the instance it names.
class PermissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The client gave up (cancelled, or its deadline passed) before the work could be kept.
class ClientGoneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The server already hosts --max-envs instances, or --max-streams streams are open.
class CapacityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A malformed request (empty env_id, action out of range, stream mixing env_ids...).
class BadRequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The server is shutting down and takes no new work.
class ShuttingDownError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sam::service

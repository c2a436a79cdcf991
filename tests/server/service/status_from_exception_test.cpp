// The error policy of the gRPC layer, one exception at a time: its status code, and the
// exception's message kept as the status message.
#include "server/service/status_from_exception.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "server/service/service_errors.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"

namespace sam::service {
namespace {

template <typename Error>
grpc::Status StatusOf(const std::string& message) {
  try {
    throw Error(message);
  } catch (...) {
    return StatusFromCurrentException();
  }
}

TEST(StatusFromException, EachErrorHasItsCodeAndKeepsItsMessage) {
  struct Case {
    grpc::Status status;
    grpc::StatusCode code;
  };
  const Case cases[] = {
      {StatusOf<UnknownEnvError>("no instance 'e7'"), grpc::StatusCode::NOT_FOUND},
      {StatusOf<sim::InvalidActionError>("action 9216 outside [0, 9216)"), grpc::StatusCode::INVALID_ARGUMENT},
      {StatusOf<sim::ConfigError>("num_cubes -1 must be at least 1"), grpc::StatusCode::INVALID_ARGUMENT},
      {StatusOf<BadRequestError>("env_id is empty"), grpc::StatusCode::INVALID_ARGUMENT},
      {StatusOf<sim::EpisodeStateError>("Step before Reset"), grpc::StatusCode::FAILED_PRECONDITION},
      {StatusOf<UnauthenticatedError>("no token"), grpc::StatusCode::UNAUTHENTICATED},
      {StatusOf<PermissionError>("'e7' belongs to 'bob'"), grpc::StatusCode::PERMISSION_DENIED},
      {StatusOf<ClientGoneError>("the client went away"), grpc::StatusCode::CANCELLED},
      {StatusOf<CapacityError>("8 instances of --max-envs 8"), grpc::StatusCode::RESOURCE_EXHAUSTED},
      {StatusOf<ShuttingDownError>("the server is shutting down"), grpc::StatusCode::UNAVAILABLE},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(c.status.error_code(), c.code) << c.status.error_message();
  }
  EXPECT_EQ(cases[0].status.error_message(), "no instance 'e7'");
  EXPECT_EQ(cases[2].status.error_message(), "num_cubes -1 must be at least 1");
  EXPECT_EQ(cases[8].status.error_message(), "8 instances of --max-envs 8");
}

TEST(StatusFromException, AnAbandonedStepIsUnavailableAndSaysWhatToDo) {
  const grpc::Status status = StatusOf<sim::StepAbandonedError>("the step was abandoned");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(status.error_message(), "the step was abandoned; Reset the instance, or use another server");
}

TEST(StatusFromException, AnythingElseIsInternal) {
  const grpc::Status standard = StatusOf<std::runtime_error>("disk full");
  EXPECT_EQ(standard.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(standard.error_message(), "internal error: disk full");
  // The std bases of the service's own errors are not mistaken for them.
  EXPECT_EQ(StatusOf<std::out_of_range>("index 3").error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(StatusOf<std::invalid_argument>("bad").error_code(), grpc::StatusCode::INTERNAL);
  grpc::Status unknown;
  try {
    throw 42;
  } catch (...) {
    unknown = StatusFromCurrentException();
  }
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::INTERNAL);
  EXPECT_EQ(unknown.error_message(), "internal error: unknown exception");
}

TEST(StatusFromException, AStoredExceptionMapsTheSameWay) {
  const std::exception_ptr error = std::make_exception_ptr(CapacityError("full"));
  const grpc::Status status = StatusFromException(error);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(status.error_message(), "full");
}

}  // namespace
}  // namespace sam::service

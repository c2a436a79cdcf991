#include "server/service/status_from_exception.h"

#include <string>

#include "server/service/service_errors.h"
#include "server/sim/config.h"
#include "server/sim/environment.h"

namespace sam::service {

grpc::Status StatusFromException(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const UnknownEnvError& e) {
    return {grpc::StatusCode::NOT_FOUND, e.what()};
  } catch (const sim::InvalidActionError& e) {
    return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const sim::ConfigError& e) {
    return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const BadRequestError& e) {
    return {grpc::StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const sim::EpisodeStateError& e) {
    return {grpc::StatusCode::FAILED_PRECONDITION, e.what()};
  } catch (const UnauthenticatedError& e) {
    return {grpc::StatusCode::UNAUTHENTICATED, e.what()};
  } catch (const PermissionError& e) {
    return {grpc::StatusCode::PERMISSION_DENIED, e.what()};
  } catch (const ClientGoneError& e) {
    return {grpc::StatusCode::CANCELLED, e.what()};
  } catch (const sim::StepAbandonedError& e) {
    return {grpc::StatusCode::UNAVAILABLE, std::string(e.what()) + "; Reset the instance, or use another server"};
  } catch (const CapacityError& e) {
    return {grpc::StatusCode::RESOURCE_EXHAUSTED, e.what()};
  } catch (const ShuttingDownError& e) {
    return {grpc::StatusCode::UNAVAILABLE, e.what()};
  } catch (const std::exception& e) {
    return {grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what()};
  } catch (...) {
    return {grpc::StatusCode::INTERNAL, "internal error: unknown exception"};
  }
}

grpc::Status StatusFromCurrentException() { return StatusFromException(std::current_exception()); }

}  // namespace sam::service

#include "server/client/rpc_code.h"

namespace sam::client {

const char* RpcCodeName(RpcCode code) {
  switch (code) {
    case RpcCode::kOk: return "OK";
    case RpcCode::kCancelled: return "CANCELLED";
    case RpcCode::kUnknown: return "UNKNOWN";
    case RpcCode::kInvalidArgument: return "INVALID_ARGUMENT";
    case RpcCode::kDeadlineExceeded: return "DEADLINE_EXCEEDED";
    case RpcCode::kNotFound: return "NOT_FOUND";
    case RpcCode::kAlreadyExists: return "ALREADY_EXISTS";
    case RpcCode::kPermissionDenied: return "PERMISSION_DENIED";
    case RpcCode::kResourceExhausted: return "RESOURCE_EXHAUSTED";
    case RpcCode::kFailedPrecondition: return "FAILED_PRECONDITION";
    case RpcCode::kAborted: return "ABORTED";
    case RpcCode::kOutOfRange: return "OUT_OF_RANGE";
    case RpcCode::kUnimplemented: return "UNIMPLEMENTED";
    case RpcCode::kInternal: return "INTERNAL";
    case RpcCode::kUnavailable: return "UNAVAILABLE";
    case RpcCode::kDataLoss: return "DATA_LOSS";
    case RpcCode::kUnauthenticated: return "UNAUTHENTICATED";
  }
  return "UNKNOWN_CODE";
}

}  // namespace sam::client

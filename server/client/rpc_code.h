// The gRPC status codes and their names, the one table of them: the client's errors and the
// server's log lines both name a status with RpcCodeName.
#pragma once

namespace sam::client {

// The gRPC status codes (same numbers as grpc::StatusCode), so callers can branch on them
// without including gRPC headers.
enum class RpcCode {
  kOk = 0,
  kCancelled = 1,
  kUnknown = 2,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kAlreadyExists = 6,
  kPermissionDenied = 7,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kAborted = 10,
  kOutOfRange = 11,
  kUnimplemented = 12,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
  kUnauthenticated = 16,
};

// "NOT_FOUND", ...: the name gRPC gives the code (grpc::StatusCode's enumerator); "UNKNOWN_CODE" for a
// number outside the table.
const char* RpcCodeName(RpcCode code);

}  // namespace sam::client

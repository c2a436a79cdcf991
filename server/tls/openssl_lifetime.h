#pragma once

namespace sam::tls {

// Initialises OpenSSL for this process without its exit-time cleanup. Call it before anything
// makes TLS credentials or keys (it is idempotent and thread-safe).
//
// Why: OpenSSL 3 frees its global state in an atexit handler, while gRPC's event-engine threads
// may still be in a TLS handshake (a channel that failed to connect keeps retrying after it is
// destroyed). The process then crashes on its way out after main returned (grpc/grpc#38539; gRPC
// itself initialises OpenSSL this way from 1.83 on, Debian 12 ships 1.51). The memory OpenSSL
// would have freed is returned by the exit itself.
void InitialiseOpenSslWithoutExitCleanup();

}  // namespace sam::tls

#include "server/tls/openssl_lifetime.h"

#include <stdexcept>

#include <openssl/crypto.h>
#include <openssl/ssl.h>

namespace sam::tls {

void InitialiseOpenSslWithoutExitCleanup() {
  static const bool initialised =
      OPENSSL_init_ssl(OPENSSL_INIT_NO_ATEXIT | OPENSSL_INIT_LOAD_SSL_STRINGS | OPENSSL_INIT_LOAD_CRYPTO_STRINGS,
                       nullptr) == 1;
  if (!initialised) throw std::runtime_error("InitialiseOpenSslWithoutExitCleanup: OPENSSL_init_ssl failed");
}

}  // namespace sam::tls

// A self-signed TLS certificate made in memory for a test server: an EC P-256 key and a
// certificate whose subject CN and DNS subject-alternative name are `name`.
#pragma once

#include <string>

namespace sam::bridge::testing {

struct CertificateAndKey {
  std::string cert_pem;
  std::string key_pem;
};

CertificateAndKey MakeSelfSignedCertificate(const std::string& name);

}  // namespace sam::bridge::testing

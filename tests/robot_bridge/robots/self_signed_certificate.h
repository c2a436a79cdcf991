// A self-signed TLS certificate made in memory for a test server: an EC P-256 key and a
// certificate whose subject CN is `name`, with `name` also as its DNS subject-alternative name
// and marked as a CA unless `name_in_common_name_only` (a bare self-signed leaf).
#pragma once

#include <string>

namespace sam::bridge::testing {

struct CertificateAndKey {
  std::string cert_pem;
  std::string key_pem;
};

CertificateAndKey MakeSelfSignedCertificate(const std::string& name, bool name_in_common_name_only = false);

}  // namespace sam::bridge::testing

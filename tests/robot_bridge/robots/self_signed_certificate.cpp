#include "tests/robot_bridge/robots/self_signed_certificate.h"

#include <memory>
#include <stdexcept>

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include "server/tls/openssl_lifetime.h"

namespace sam::bridge::testing {

namespace {

void Check(bool ok, const char* call) {
  if (!ok) throw std::runtime_error(std::string("OpenSSL ") + call + " failed");
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(size));
}

}  // namespace

CertificateAndKey MakeSelfSignedCertificate(const std::string& name, bool name_in_common_name_only) {
  sam::tls::InitialiseOpenSslWithoutExitCleanup();
  std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key(EVP_EC_gen("P-256"), EVP_PKEY_free);
  Check(key != nullptr, "EVP_EC_gen");
  std::unique_ptr<X509, decltype(&X509_free)> cert(X509_new(), X509_free);
  Check(cert != nullptr, "X509_new");
  Check(X509_set_version(cert.get(), 2) == 1, "X509_set_version");
  static long serial = 1;
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), serial++);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 24 * 3600);
  Check(X509_set_pubkey(cert.get(), key.get()) == 1, "X509_set_pubkey");
  X509_NAME* subject = X509_get_subject_name(cert.get());
  Check(X509_NAME_add_entry_by_txt(subject, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(name.c_str()),
                                   -1, -1, 0) == 1,
        "X509_NAME_add_entry_by_txt");
  Check(X509_set_issuer_name(cert.get(), subject) == 1, "X509_set_issuer_name");

  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, cert.get(), cert.get(), nullptr, nullptr, 0);
  const std::string extensions[][2] = {{"subjectAltName", "DNS:" + name}, {"basicConstraints", "critical,CA:TRUE"}};
  for (const auto& [extension_name, value] : extensions) {
    if (name_in_common_name_only) break;
    X509_EXTENSION* extension = X509V3_EXT_conf(nullptr, &context, extension_name.c_str(), value.c_str());
    Check(extension != nullptr, "X509V3_EXT_conf");
    Check(X509_add_ext(cert.get(), extension, -1) == 1, "X509_add_ext");
    X509_EXTENSION_free(extension);
  }
  Check(X509_sign(cert.get(), key.get(), EVP_sha256()) > 0, "X509_sign");

  std::unique_ptr<BIO, decltype(&BIO_free)> cert_bio(BIO_new(BIO_s_mem()), BIO_free);
  std::unique_ptr<BIO, decltype(&BIO_free)> key_bio(BIO_new(BIO_s_mem()), BIO_free);
  Check(PEM_write_bio_X509(cert_bio.get(), cert.get()) == 1, "PEM_write_bio_X509");
  Check(PEM_write_bio_PrivateKey(key_bio.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) == 1,
        "PEM_write_bio_PrivateKey");
  return {BioText(cert_bio.get()), BioText(key_bio.get())};
}

}  // namespace sam::bridge::testing

// Token authentication (UNAUTHENTICATED) and TLS with a self-signed certificate made by
// openssl at test time.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

using client::RpcCode;

TEST(EnvServerSecurity, TokenIsRequiredOnEveryEnvironmentCall) {
  auto options = TestServerOptions();
  options.service.token = "s3cret-token";
  auto server = StartServer(options);

  auto anonymous = ClientFor(*server);
  try {
    anonymous->GetServerInfo();
    FAIL() << "a call without a token was served";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), RpcCode::kUnauthenticated);
    EXPECT_NE(error.server_message().find("Bearer"), std::string::npos) << error.what();
  }
  auto wrong = ClientFor(*server, "s3cret-tokem");
  EXPECT_EQ(CodeOf([&] { wrong->CreateEnv({}); }), RpcCode::kUnauthenticated);
  EXPECT_EQ(CodeOf([&] { wrong->Step("whatever", 0); }), RpcCode::kUnauthenticated);
  auto prefix = ClientFor(*server, "s3cret");
  EXPECT_EQ(CodeOf([&] { prefix->GetServerInfo(); }), RpcCode::kUnauthenticated);

  auto right = ClientFor(*server, "s3cret-token");
  client::RemoteEnvironment env(right, {"SmallEmpty", {}, 3});
  env.Reset(3);
  EXPECT_EQ(env.Step(4000).info.steps, 1);
  EXPECT_EQ(CodeOf([&] { wrong->Step(env.env_id(), 0); }), RpcCode::kUnauthenticated);
  auto stream = wrong->OpenStepStream(env.env_id());
  EXPECT_EQ(CodeOf([&] { stream->Step(0); }), RpcCode::kUnauthenticated);
  EXPECT_EQ(env.Step(4000).info.steps, 2);  // untouched by the rejected calls
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(EnvServerSecurity, TlsServesClientsThatTrustTheCertificateOnly) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sam_tls_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string command = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
                              "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
                              (dir / "key.pem").string() + " -out " + (dir / "cert.pem").string() +
                              " 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << "openssl is needed to make the test certificate";

  auto options = TestServerOptions();
  options.tls_cert_path = (dir / "cert.pem").string();
  options.tls_key_path = (dir / "key.pem").string();
  auto server = StartServer(options);

  client::EnvClientOptions trusted;
  trusted.address = server->address();
  trusted.use_tls = true;
  trusted.tls_root_certs_pem = ReadText(dir / "cert.pem");
  trusted.tls_server_name_override = "localhost";
  auto tls_client = std::make_shared<client::EnvClient>(trusted);
  client::RemoteEnvironment env(tls_client, {"SmallEmpty", {}, 9});
  env.Reset(9);
  EXPECT_EQ(env.Step(4000).info.steps, 1);

  client::EnvClientOptions plaintext;
  plaintext.address = server->address();
  plaintext.call_timeout = std::chrono::milliseconds(3000);
  EXPECT_NE(CodeOf([&] { client::EnvClient(plaintext).GetServerInfo(); }), RpcCode::kOk);

  client::EnvClientOptions untrusting = trusted;
  untrusting.tls_root_certs_pem.clear();  // system roots do not know our self-signed cert
  untrusting.call_timeout = std::chrono::milliseconds(3000);
  EXPECT_EQ(CodeOf([&] { client::EnvClient(untrusting).GetServerInfo(); }), RpcCode::kUnavailable);
  std::filesystem::remove_all(dir);
}

TEST(EnvServerSecurity, TlsNeedsBothCertificateAndKey) {
  auto options = TestServerOptions();
  options.tls_cert_path = "/nonexistent/cert.pem";
  EXPECT_THROW(StartServer(options), std::runtime_error);
  options.tls_key_path = "/nonexistent/key.pem";
  try {
    StartServer(options);
    FAIL() << "a server started with unreadable TLS files";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace sam::testing

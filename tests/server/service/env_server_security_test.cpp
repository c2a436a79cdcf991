// Token authentication (UNAUTHENTICATED) and TLS with a self-signed certificate made by
// openssl at test time.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "server/harness/server_process.h"
#include "server/service/access_tokens.h"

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

TEST(EnvServerSecurity, InstanceIdsAreUnguessable) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  std::set<std::string> ids;
  for (int i = 0; i < 8; ++i) {
    const std::string id = client->CreateEnv({}).env_id;
    ASSERT_EQ(id.size(), 4u + 32u) << id << ": 'env-' and 128 bits in hex";
    EXPECT_EQ(id.find_first_not_of("0123456789abcdef", 4), std::string::npos) << id;
    ids.insert(id.substr(4));
    client->CloseEnv(id);
  }
  EXPECT_EQ(ids.size(), 8u);
  // No shared prefix or counter: consecutive ids differ in their first and last characters too.
  std::set<char> first_characters;
  for (const std::string& id : ids) first_characters.insert(id.front());
  EXPECT_GT(first_characters.size(), 1u);
}

TEST(EnvServerSecurity, InstancesBelongToTheTokenThatCreatedThem) {
  auto options = TestServerOptions();
  options.service.named_tokens = {{"alice", "alice-secret-0123456789"}, {"bob", "bob-secret-9876543210"}};
  auto server = StartServer(options);
  auto alice = ClientFor(*server, "alice-secret-0123456789");
  auto bob = ClientFor(*server, "bob-secret-9876543210");
  client::RemoteEnvironment alices(alice, {"SmallEmpty", {}, 1});
  alices.Reset(1);
  EXPECT_EQ(CodeOf([&] { bob->Step(alices.env_id(), 4000); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(CodeOf([&] { bob->Reset(alices.env_id()); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(CodeOf([&] { bob->CloseEnv(alices.env_id()); }), RpcCode::kPermissionDenied);
  auto stream = bob->OpenStepStream(alices.env_id());
  EXPECT_EQ(CodeOf([&] { stream->Step(4000); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(alices.Step(4000).info.steps, 1);  // untouched by bob's attempts
  client::RemoteEnvironment bobs(bob, {"SmallEmpty", {}, 2});
  bobs.Reset(2);
  EXPECT_EQ(CodeOf([&] { alice->Step(bobs.env_id(), 4000); }), RpcCode::kPermissionDenied);
  EXPECT_EQ(bobs.Step(4000).info.steps, 1);
  EXPECT_EQ(CodeOf([&] { ClientFor(*server, "carol")->GetServerInfo(); }), RpcCode::kUnauthenticated);
}

std::filesystem::path WriteTempFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::ofstream(path) << text;
  return path;
}

TEST(EnvServerSecurity, TokenFilesNameTheirTokensAndBadOnesSayWhatIsWrong) {
  const auto good =
      WriteTempFile("sam_tokens_good", "# learners\nlearner-1 aaaaaaaaaaaaaaaa\n\nlearner-2 bbbbbbbbbbbbbbbb\n");
  const auto tokens = service::ReadTokenFile(good.string());
  ASSERT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens[1].name, "learner-2");
  const service::AccessTokens access(tokens);
  EXPECT_EQ(access.Match("Bearer bbbbbbbbbbbbbbbb").value_or(""), "learner-2");
  EXPECT_FALSE(access.Match("Bearer bbbbbbbbbbbbbbb").has_value());
  EXPECT_FALSE(access.Match("bbbbbbbbbbbbbbbb").has_value());

  const auto bare = WriteTempFile("sam_tokens_bare", "just-one-secret\n");
  EXPECT_EQ(service::ReadTokenFile(bare.string()).at(0).name, "default");

  auto message_of = [](const std::string& text) {
    const auto path = WriteTempFile("sam_tokens_bad", text);
    try {
      service::ReadTokenFile(path.string());
    } catch (const std::runtime_error& error) {
      std::filesystem::remove(path);
      return std::string(error.what());
    }
    std::filesystem::remove(path);
    return std::string("accepted");
  };
  EXPECT_NE(message_of("a b c\n").find("line 1"), std::string::npos);
  EXPECT_NE(message_of("a same\nb same\n").find("also another name's token"), std::string::npos);
  EXPECT_NE(message_of("a one\na two\n").find("given twice"), std::string::npos);
  EXPECT_NE(message_of("# nothing\n").find("holds no token"), std::string::npos);
  EXPECT_NE(message_of("bare\nnamed token\n").find("bare TOKEN"), std::string::npos);
  std::filesystem::remove(good);
  std::filesystem::remove(bare);
}

TEST(EnvServerSecurity, TheBinaryTakesItsTokenFromAFileOrTheEnvironment) {
  const auto file = WriteTempFile("sam_tokens_binary", "ci-learner file-secret-123456\n");
  {
    service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--token-file", file.string()});
    client::EnvClientOptions options;
    options.address = server.address();
    options.token = "file-secret-123456";
    EXPECT_EQ(CodeOf([&] { client::EnvClient(options).GetServerInfo(); }), RpcCode::kOk);
    options.token.clear();
    EXPECT_EQ(CodeOf([&] { client::EnvClient(options).GetServerInfo(); }), RpcCode::kUnauthenticated);
  }
  ::setenv("SAM_TOKEN", "env-secret-654321", 1);
  {
    service::ServerProcess server(SAM_ENV_SERVER_BINARY, {});
    ::unsetenv("SAM_TOKEN");
    client::EnvClientOptions options;
    options.address = server.address();
    options.token = "env-secret-654321";
    EXPECT_EQ(CodeOf([&] { client::EnvClient(options).GetServerInfo(); }), RpcCode::kOk);
    options.token = "file-secret-123456";
    EXPECT_EQ(CodeOf([&] { client::EnvClient(options).GetServerInfo(); }), RpcCode::kUnauthenticated);
  }
  ::unsetenv("SAM_TOKEN");
  std::filesystem::remove(file);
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
  const std::string command =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      (dir / "key.pem").string() + " -out " + (dir / "cert.pem").string() + " 2>/dev/null";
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
  EXPECT_THROW(StartServer(options), std::invalid_argument) << "a flag left out is bad input (exit 2)";
  options.tls_key_path = "/nonexistent/key.pem";
  try {
    StartServer(options);
    FAIL() << "a server started with unreadable TLS files";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace sam::testing

// The C++ client's own behaviour: deadlines, errors that name the RPC, address and code, and
// server lists.
#include <gtest/gtest.h>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

TEST(EnvClient, UnreachableServerFailsWithinTheDeadlineNamingTheAddress) {
  // A port nothing listens on: bind one, learn its number, close it.
  auto server = StartServer();
  const std::string address = server->address();
  server.reset();

  client::EnvClientOptions options;
  options.address = address;
  options.call_timeout = std::chrono::milliseconds(300);
  options.connect_timeout = std::chrono::milliseconds(300);
  client::EnvClient client(options);
  const auto start = std::chrono::steady_clock::now();
  try {
    client.Connect();
    FAIL() << "connected to a closed port";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), client::RpcCode::kUnavailable);
    EXPECT_NE(std::string(error.what()).find(address), std::string::npos) << error.what();
  }
  try {
    client.CreateEnv({});
    FAIL() << "a call to a closed port succeeded";
  } catch (const client::EnvClientError& error) {
    EXPECT_TRUE(error.code() == client::RpcCode::kUnavailable || error.code() == client::RpcCode::kDeadlineExceeded)
        << error.what();
    EXPECT_EQ(error.rpc(), "CreateEnv");
    EXPECT_EQ(error.address(), address);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(EnvClient, ErrorMessageNamesRpcAddressCodeAndServerMessage) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  try {
    client->Reset("env-unknown");
    FAIL();
  } catch (const client::EnvClientError& error) {
    const std::string text = error.what();
    EXPECT_EQ(text.rfind("Reset to " + server->address() + " failed: NOT_FOUND: ", 0), 0u) << text;
    EXPECT_NE(text.find("env-unknown"), std::string::npos) << text;
  }
}

TEST(EnvClient, RemoteEnvironmentClosesItsInstanceWhenDestroyed) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  {
    client::RemoteEnvironment env(client, {"SmallEmpty", {}, 1});
    EXPECT_EQ(client->GetServerInfo().envs_in_use, 1);
  }
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 0);
}

TEST(EnvClient, RpcCodeNameIsGrpcsName) {
  EXPECT_STREQ(client::RpcCodeName(client::RpcCode::kNotFound), "NOT_FOUND");
  EXPECT_STREQ(client::RpcCodeName(client::RpcCode::kResourceExhausted), "RESOURCE_EXHAUSTED");
  EXPECT_STREQ(client::RpcCodeName(static_cast<client::RpcCode>(99)), "UNKNOWN_CODE");
}

TEST(EnvClient, ParseServerAddressSplitsHostAndPort) {
  const client::ServerAddress address = client::ParseServerAddress(" sim-1.lab:50051 ");
  EXPECT_EQ(address.host, "sim-1.lab");
  EXPECT_EQ(address.port, 50051);
  EXPECT_EQ(client::ParseServerAddress("[::1]:7").host, "[::1]");
  try {
    client::ParseServerAddress("sim-1.lab");
    ADD_FAILURE() << "an address without a port was taken";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'sim-1.lab' is not host:port with a port in [1, 65535]"),
              std::string::npos)
        << error.what();
  }
}

TEST(EnvClient, ParseServerListSplitsAndValidates) {
  EXPECT_EQ(client::ParseServerList("a:50051, b:50052"), (std::vector<std::string>{"a:50051", "b:50052"}));
  EXPECT_EQ(client::ParseServerList("[::1]:7"), (std::vector<std::string>{"[::1]:7"}));
  for (const char* bad : {"", "a", "a:", ":50051", "a:0", "a:70000", "a:50051,", "a:5x"}) {
    EXPECT_THROW(client::ParseServerList(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace sam::testing

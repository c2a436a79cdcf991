// The server-connection helpers: the token a run sends, the servers' addresses.
#include "learner/vector_env/server_connection.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

TEST(ResolveToken, FileBeforeEnvironmentTrailingWhitespaceDropped) {
  const fs::path file = fs::temp_directory_path() / ("sam_token_" + std::to_string(::getpid()));
  std::ofstream(file) << "abc def \t\r\n\n";
  ::setenv("SAM_TOKEN", "from-env\n", 1);
  EXPECT_EQ(ResolveToken(file.string()), "abc def");
  EXPECT_EQ(ResolveToken(""), "from-env");
  ::unsetenv("SAM_TOKEN");
  EXPECT_EQ(ResolveToken(""), "");
  fs::remove(file);
  try {
    ResolveToken(file.string());
    FAIL() << "an absent token file was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

TEST(ClientOptionsFor, CallsWaitTwentySecondsUnlessTheConnectionSaysOtherwise) {
  ServerConnection connection;
  EXPECT_EQ(ClientOptionsFor("127.0.0.1:1", connection).call_timeout, std::chrono::milliseconds(20000));
  connection.call_timeout_s = 90.5;  // a robot bridge: a Reset waits up to a minute for the table
  const client::EnvClientOptions options = ClientOptionsFor("127.0.0.1:1", connection);
  EXPECT_EQ(options.call_timeout, std::chrono::milliseconds(90500));
  EXPECT_EQ(options.address, "127.0.0.1:1");
}

TEST(ServerAddresses, NamesExpandToOneServerPerAddress) {
  EXPECT_EQ(ExpandServerAddresses({"localhost:50051"}), (std::vector<std::string>{"127.0.0.1:50051"}));
  EXPECT_EQ(ExpandServerAddresses({"10.1.2.3:7", "[::1]:9"}), (std::vector<std::string>{"10.1.2.3:7", "[::1]:9"}));
  EXPECT_THROW(ExpandServerAddresses({"no-such-host.invalid:1"}), std::runtime_error);
}

}  // namespace
}  // namespace sam::learner

// The flags that say how to reach servers, parsed by CLI11 as the mains parse them.
#include "learner/vector_env/server_flags.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace sam::learner {
namespace {

// Parses `arguments` as a main would; returns false when CLI11 refuses them.
bool Parse(ServerFlags& flags, std::vector<std::string> arguments) {
  CLI::App app{"test"};
  flags.AddTo(app);
  arguments.insert(arguments.begin(), "test");
  std::vector<const char*> argv;
  for (const std::string& argument : arguments) argv.push_back(argument.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    return true;
  } catch (const CLI::ParseError&) {
    return false;
  }
}

TEST(ServerFlags, CallTimeoutReachesTheConnectionOnlyWhenGiven) {
  ServerFlags absent;
  ASSERT_TRUE(Parse(absent, {"--servers", "a:1,b:2"}));
  EXPECT_FALSE(absent.Connection().call_timeout_s.has_value());
  EXPECT_EQ(absent.ServerList(), (std::vector<std::string>{"a:1", "b:2"}));

  ServerFlags given;
  ASSERT_TRUE(Parse(given, {"--servers", "a:1", "--call-timeout", "120"}));
  ASSERT_TRUE(given.Connection().call_timeout_s.has_value());
  EXPECT_DOUBLE_EQ(*given.Connection().call_timeout_s, 120.0);
}

TEST(ServerFlags, ACallTimeoutOutOfRangeIsRefused) {
  for (const char* bad : {"0", "-5", "0.01", "1e9", "nan", "soon"}) {
    ServerFlags flags;
    EXPECT_FALSE(Parse(flags, {"--call-timeout", bad})) << bad;
  }
}

}  // namespace
}  // namespace sam::learner

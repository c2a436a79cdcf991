// sam_eval --servers runs an episode through sam_robot_bridge --fake-world, both real processes:
// the learner's remote environments need nothing else to drive the bridge.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "server/harness/server_process.h"

namespace sam::testing {
namespace {

TEST(SamEvalThroughTheBridge, ARandomPolicyPlaysAnEpisodeOfTheFakeWorld) {
  service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--fake-world"});
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path out = std::filesystem::path(tmp != nullptr ? tmp : "/tmp") / "sam_eval_through_bridge";
  std::filesystem::remove_all(out);
  // A short episode: it ends after three steps without a delivered cube.
  const std::string command = std::string(SAM_EVAL_BINARY) + " --random --env SmallEmpty --episodes 1 --seed 3" +
                              " --set inactivity_cutoff=3 --servers " + bridge.address() + " --out " + out.string() +
                              " > " + (out.string() + ".log") + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(out.string() + ".log");
  std::stringstream log_text;
  log_text << log.rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log_text.str();
  std::ifstream eval(out / "eval.json");
  ASSERT_TRUE(eval.good()) << log_text.str();
  std::stringstream json;
  json << eval.rdbuf();
  EXPECT_NE(json.str().find("\"episodes\""), std::string::npos) << json.str();
  EXPECT_EQ(bridge.Stop(), 0);
}

}  // namespace
}  // namespace sam::testing

// sam_eval --servers runs an episode through sam_robot_bridge --fake-world, both real processes:
// the learner's remote environments need nothing else to drive the bridge, and --video records
// the mirror's scene through GetScene.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "server/harness/server_process.h"

namespace sam::testing {
namespace {

TEST(SamEvalThroughTheBridge, ARandomPolicyPlaysAndRecordsAnEpisodeOfTheFakeWorld) {
  service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--fake-world"});
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path out = std::filesystem::path(tmp != nullptr ? tmp : "/tmp") / "sam_eval_through_bridge";
  std::filesystem::remove_all(out);
  // A short episode: it ends after three steps without a delivered cube.
  const std::string command = std::string(SAM_EVAL_BINARY) + " --random --env SmallEmpty --episodes 1 --seed 3" +
                              " --set inactivity_cutoff=3 --video --call-timeout 120 --servers " + bridge.address() +
                              " --out " + out.string() + " > " + (out.string() + ".log") + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(out.string() + ".log");
  std::stringstream log_text;
  log_text << log.rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log_text.str();
  std::ifstream eval(out / "eval.json");
  ASSERT_TRUE(eval.good()) << log_text.str();
  std::stringstream json;
  json << eval.rdbuf();
  EXPECT_NE(json.str().find("\"episodes\": 1"), std::string::npos) << json.str();
  const bool mp4 = std::filesystem::is_regular_file(out / "episode_0.mp4");
  const bool frames = std::filesystem::is_directory(out / "episode_0_frames");
  ASSERT_TRUE(mp4 || frames) << "no video of the episode\n" << log_text.str();
  if (frames) {
    // The first frame before the first step, then one per step: three steps end the episode.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out / "episode_0_frames"),
                            std::filesystem::directory_iterator()),
              4);
  } else {
    EXPECT_GT(std::filesystem::file_size(out / "episode_0.mp4"), 1000u);
  }
  EXPECT_NE(json.str().find("episode_0"), std::string::npos) << "eval.json names the video: " << json.str();
  EXPECT_EQ(bridge.Stop(), 0);
}

}  // namespace
}  // namespace sam::testing

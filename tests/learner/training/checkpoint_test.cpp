// Checkpoints you can trust: a manifest with every file's CRC-32C and the format version, the two
// newest kept, and a resume that refuses a corrupt checkpoint by file name and falls back to the
// previous one with a warning. Real tiny runs, real files, real flipped bytes.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "learner/config/config_loading.h"
#include "learner/outputs/file_digest.h"
#include "learner/training/checkpoint.h"
#include "learner/training/trainer.h"
#include "tests/learner/training/tiny_run.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

// Every spdlog line while it lives.
class LogCapture {
 public:
  LogCapture() : sink_(std::make_shared<spdlog::sinks::ostream_sink_mt>(text_)) {
    spdlog::default_logger()->sinks().push_back(sink_);
  }
  ~LogCapture() {
    auto& sinks = spdlog::default_logger()->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
  }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink_;
};

// tiny_run.h's run made longer (10 + 40 transitions) with longer episodes, so that the
// checkpoints at 30 and 40 fall inside an episode that a resume must replay.
TrainerOptions RunOptions(const std::string& name) {
  TrainerOptions options = Options(name);
  ApplyOverrides(options.config,
                 {"total_timesteps=40", "inactivity_cutoff=15", "visualization_freq_episodes=10", "seed=11"});
  Validate(options.config);
  return options;
}

// One run stopped at 40 of 50 transitions, with checkpoints at 30 and 40; each test copies it.
// (One per process: ctest runs each test in its own, perhaps several at once.)
const fs::path& BaseRun() {
  static const fs::path base = [] {
    TrainerOptions options = RunOptions("sam_checkpoint_base_" + std::to_string(::getpid()));
    options.stop_after_transitions = 40;
    Train(options);
    return fs::path(options.out_dir);
  }();
  return base;
}

TrainerOptions CopyOfBaseRun(const std::string& name) {
  TrainerOptions options = RunOptions(name);
  fs::copy(BaseRun(), options.out_dir, fs::copy_options::recursive);
  options.resume = true;
  options.stop_after_transitions = 31;  // one round after the checkpoint resumed from
  return options;
}

const fs::path kNewest = "checkpoints/checkpoint_00000040";
const fs::path kPrevious = "checkpoints/checkpoint_00000030";

void FlipByte(const fs::path& path, std::function<std::uintmax_t(std::uintmax_t)> offset_of_size) {
  const std::uintmax_t offset = offset_of_size(fs::file_size(path));
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekg(static_cast<std::streamoff>(offset));
  const char byte = static_cast<char>(file.get());
  file.seekp(static_cast<std::streamoff>(offset));
  file.put(static_cast<char>(byte ^ 0x5a));
  ASSERT_TRUE(file.good()) << path;
}

// Makes the manifest agree with a file as it is now, as a consistent but wrong checkpoint would.
void RewriteManifestEntry(const fs::path& checkpoint, const std::string& file) {
  std::ifstream in(checkpoint / "manifest.json");
  nlohmann::json manifest = nlohmann::json::parse(in);
  const FileDigest digest = DigestFile((checkpoint / file).string());
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", digest.crc32c);
  manifest["files"][file] = {{"bytes", digest.bytes}, {"crc32c", hex}};
  std::ofstream(checkpoint / "manifest.json") << manifest.dump(1);
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Checkpoints, TheTwoNewestAreKeptEachWithAManifestOfChecksums) {
  const fs::path run = BaseRun();
  std::vector<std::string> folders;
  for (const auto& entry : fs::directory_iterator(run / "checkpoints")) {
    if (entry.is_directory()) folders.push_back(entry.path().filename().string());
  }
  std::sort(folders.begin(), folders.end());
  EXPECT_EQ(folders, (std::vector<std::string>{"checkpoint_00000030", "checkpoint_00000040"}));
  EXPECT_EQ(ReadText(run / "checkpoints/latest"), "checkpoint_00000040\n");
  for (const fs::path& checkpoint : {run / kPrevious, run / kNewest}) {
    const nlohmann::json manifest = nlohmann::json::parse(ReadText(checkpoint / "manifest.json"));
    EXPECT_EQ(manifest.at("format_version"), kCheckpointFormatVersion);
    for (const char* file :
         {"online_network.pt", "target_network.pt", "optimizer.pt", "replay_buffer.bin", "state.json", "config.yml"}) {
      const FileDigest digest = DigestFile((checkpoint / file).string());
      EXPECT_EQ(manifest["files"][file]["bytes"].get<std::uint64_t>(), digest.bytes) << checkpoint << " " << file;
      EXPECT_EQ(std::stoul(manifest["files"][file]["crc32c"].get<std::string>(), nullptr, 16), digest.crc32c)
          << checkpoint << " " << file;
    }
  }
}

struct Corruption {
  std::string name;
  std::string file;  // what the warning must name
  std::function<void(const fs::path& run)> apply;
};

void PrintTo(const Corruption& corruption, std::ostream* out) { *out << corruption.name; }

class CorruptNewestCheckpoint : public ::testing::TestWithParam<Corruption> {};

TEST_P(CorruptNewestCheckpoint, ResumeFallsBackToThePreviousOneWithAWarning) {
  const Corruption& corruption = GetParam();
  TrainerOptions options = CopyOfBaseRun("sam_checkpoint_" + corruption.name);
  corruption.apply(options.out_dir);
  LogCapture log;
  const TrainerResult result = Train(options);
  EXPECT_EQ(fs::path(result.resumed_from).filename(), "checkpoint_00000030");
  EXPECT_EQ(result.transitions, 31);
  const std::string text = log.text();
  EXPECT_NE(text.find("checkpoint_00000040"), std::string::npos) << text;
  EXPECT_NE(text.find(corruption.file), std::string::npos) << text;
  EXPECT_NE(text.find("falling back to the previous checkpoint"), std::string::npos) << text;
}

INSTANTIATE_TEST_SUITE_P(
    Files, CorruptNewestCheckpoint,
    ::testing::Values(Corruption{"replay_table", "replay_buffer.bin",
                                 [](const fs::path& run) {  // a frame id of the last transition
                                   FlipByte(run / kNewest / "replay_buffer.bin",
                                            [](auto size) { return size - 12 - 20 + 1; });
                                 }},
                      Corruption{"replay_table_with_matching_checksum", "replay_buffer.bin",
                                 [](const fs::path& run) {  // the index itself is checked, not just the checksum
                                   FlipByte(run / kNewest / "replay_buffer.bin",
                                            [](auto size) { return size - 12 - 20 + 1; });
                                   RewriteManifestEntry(run / kNewest, "replay_buffer.bin");
                                 }},
                      Corruption{"replay_end", "replay_buffer.bin",
                                 [](const fs::path& run) {
                                   FlipByte(run / kNewest / "replay_buffer.bin", [](auto size) { return size - 1; });
                                 }},
                      Corruption{"weights", "online_network.pt",
                                 [](const fs::path& run) {
                                   FlipByte(run / kNewest / "online_network.pt", [](auto size) { return size / 2; });
                                 }},
                      Corruption{"optimizer", "optimizer.pt",
                                 [](const fs::path& run) {
                                   FlipByte(run / kNewest / "optimizer.pt", [](auto size) { return size - 100; });
                                 }},
                      Corruption{"state_of_another_checkpoint", "state.json",
                                 [](const fs::path& run) {  // consistent JSON, checksum to match, wrong checkpoint
                                   fs::copy_file(run / kPrevious / "state.json", run / kNewest / "state.json",
                                                 fs::copy_options::overwrite_existing);
                                   RewriteManifestEntry(run / kNewest, "state.json");
                                 }},
                      Corruption{"state_with_a_wrong_count", "state.json",
                                 [](const fs::path& run) {
                                   nlohmann::json state = nlohmann::json::parse(ReadText(run / kNewest / "state.json"));
                                   state["episodes"] = state["episodes"].get<int>() + 1;
                                   std::ofstream(run / kNewest / "state.json") << state.dump(1);
                                   RewriteManifestEntry(run / kNewest, "state.json");
                                 }},
                      Corruption{"missing_manifest_entry_file", "config.yml",
                                 [](const fs::path& run) { fs::remove(run / kNewest / "config.yml"); }}),
    [](const ::testing::TestParamInfo<Corruption>& info) { return info.param.name; });

TEST(Checkpoints, NoUsableCheckpointIsRefusedNamingEachFile) {
  TrainerOptions options = CopyOfBaseRun("sam_checkpoint_both_corrupt");
  FlipByte(fs::path(options.out_dir) / kNewest / "replay_buffer.bin", [](auto size) { return size / 3; });
  FlipByte(fs::path(options.out_dir) / kPrevious / "target_network.pt", [](auto size) { return size / 2; });
  try {
    Train(options);
    FAIL() << "resumed from corrupt checkpoints";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("checkpoint_00000040"), std::string::npos) << what;
    EXPECT_NE(what.find("replay_buffer.bin"), std::string::npos) << what;
    EXPECT_NE(what.find("checkpoint_00000030"), std::string::npos) << what;
    EXPECT_NE(what.find("target_network.pt"), std::string::npos) << what;
  }
}

TEST(Checkpoints, AnotherFormatIsRefusedNamingBothVersions) {
  TrainerOptions options = CopyOfBaseRun("sam_checkpoint_old_format");
  for (const fs::path& checkpoint : {kNewest, kPrevious})
    fs::remove(fs::path(options.out_dir) / checkpoint / "manifest.json");
  try {
    Train(options);
    FAIL() << "resumed from a format-1 checkpoint";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("format version 1"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("format version 2"), std::string::npos) << error.what();
  }
  options = CopyOfBaseRun("sam_checkpoint_new_format");
  const fs::path manifest = fs::path(options.out_dir) / kNewest / "manifest.json";
  nlohmann::json json = nlohmann::json::parse(ReadText(manifest));
  json["format_version"] = 3;
  std::ofstream(manifest) << json.dump(1);
  EXPECT_THROW(
      {
        try {
          Train(options);
        } catch (const std::runtime_error& error) {
          EXPECT_NE(std::string(error.what()).find("format version 3"), std::string::npos) << error.what();
          throw;
        }
      },
      std::runtime_error);
}

// The same through the command line: `sam_learner --resume` warns and goes on.
TEST(Checkpoints, TheBinaryResumesFromThePreviousCheckpointWithAWarning) {
  const TrainerOptions options = CopyOfBaseRun("sam_checkpoint_binary");
  FlipByte(fs::path(options.out_dir) / kNewest / "replay_buffer.bin", [](auto size) { return size - 12 - 20 + 1; });
  const fs::path err = fs::path(options.out_dir) / "output.txt";
  const std::string command = std::string(SAM_LEARNER_BINARY) + " --resume " + options.out_dir +
                              " --stop-after 31 --no-progress --device cpu > " + err.string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << ReadText(err);
  const std::string text = ReadText(err);
  EXPECT_NE(text.find("checkpoint_00000040"), std::string::npos) << text;
  EXPECT_NE(text.find("replay_buffer.bin"), std::string::npos) << text;
  EXPECT_NE(text.find("falling back to the previous checkpoint"), std::string::npos) << text;
  EXPECT_NE(text.find("resumed " + (fs::path(options.out_dir) / kPrevious).string()), std::string::npos) << text;
}

}  // namespace
}  // namespace sam::learner

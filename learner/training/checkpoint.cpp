#include "learner/training/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "learner/outputs/file_digest.h"
#include "server/files/atomic_file.h"

namespace sam::learner {
namespace fs = std::filesystem;
namespace {

constexpr const char* kManifest = "manifest.json";
constexpr const char* kState = "state.json";
constexpr const char* kReplay = "replay_buffer.bin";
const std::vector<std::string>& CheckpointFiles() {
  static const std::vector<std::string> files = {
      "online_network.pt", "target_network.pt", "optimizer.pt", kReplay, kState, "config.yml"};
  return files;
}

std::string CheckpointName(std::int64_t timestep) {
  char name[64];
  std::snprintf(name, sizeof(name), "checkpoint_%08lld", static_cast<long long>(timestep));
  return name;
}

// checkpoint_<digits> -> the number; -1 for any other name (".tmp" folders included).
std::int64_t CheckpointNumber(const std::string& name) {
  const std::string prefix = "checkpoint_";
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0 || name.size() > prefix.size() + 18) {
    return -1;
  }
  const std::string digits = name.substr(prefix.size());
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) return -1;
  return std::stoll(digits);
}

std::string Hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof(text), "%08x", value);
  return text;
}

void WritePlainFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// Gradient steps a run has taken after `timestep` transitions: one per update once the
// transition index reaches learning_starts and the replay holds a batch.
std::int64_t ExpectedTrainSteps(std::int64_t timestep, const CheckpointExpectations& e) {
  if (e.replay_capacity < e.batch_size) return 0;
  const std::int64_t first = std::max<std::int64_t>(e.learning_starts, e.batch_size - 1);
  return std::max<std::int64_t>(0, timestep - first) * e.updates_per_transition;
}

void VerifyManifest(const fs::path& dir) {
  const std::string checkpoint = dir.string();
  if (!fs::exists(dir / kManifest)) {
    if (fs::exists(dir / kState)) {
      throw CheckpointFormatError("checkpoint '" + checkpoint + "' is format version 1 (it has no " + kManifest +
                                  "); this sam_learner reads format version " +
                                  std::to_string(kCheckpointFormatVersion) +
                                  " only: start the run again, or resume it with the sam_learner that wrote it");
    }
    throw CorruptCheckpointError(checkpoint, kManifest, "is missing");
  }
  nlohmann::json manifest;
  try {
    std::ifstream in(dir / kManifest);
    manifest = nlohmann::json::parse(in);
    const int version = manifest.at("format_version");
    if (version != kCheckpointFormatVersion) {
      throw CheckpointFormatError("checkpoint '" + checkpoint + "' is format version " + std::to_string(version) +
                                  "; this sam_learner reads format version " +
                                  std::to_string(kCheckpointFormatVersion) + " only");
    }
    for (const std::string& file : CheckpointFiles()) {
      const auto& entry = manifest.at("files").at(file);
      const FileDigest listed{entry.at("bytes").get<std::uint64_t>(),
                              static_cast<std::uint32_t>(
                                  std::stoul(entry.at("crc32c").get<std::string>(), nullptr, 16))};
      if (!fs::exists(dir / file)) throw CorruptCheckpointError(checkpoint, file, "is missing");
      const FileDigest actual = DigestFile((dir / file).string());
      if (!(actual == listed)) {
        throw CorruptCheckpointError(checkpoint, file,
                                     "has " + std::to_string(actual.bytes) + " bytes with CRC-32C " +
                                         Hex(actual.crc32c) + "; the manifest says " + std::to_string(listed.bytes) +
                                         " bytes with CRC-32C " + Hex(listed.crc32c));
      }
    }
  } catch (const nlohmann::json::exception& error) {
    throw CorruptCheckpointError(checkpoint, kManifest, std::string("is malformed: ") + error.what());
  } catch (const std::logic_error& error) {  // std::stoul
    throw CorruptCheckpointError(checkpoint, kManifest, std::string("holds a malformed checksum: ") + error.what());
  }
}

// state.json against itself, the folder's name, the run and the replay buffer.
void CheckState(const fs::path& dir, const TrainingState& state, const CheckpointExpectations& e,
                const ReplayBuffer& replay) {
  auto fail = [&](const std::string& what) { throw CorruptCheckpointError(dir.string(), kState, what); };
  const std::int64_t named = CheckpointNumber(dir.filename().string());
  if (state.timestep != named) {
    fail("says " + std::to_string(state.timestep) + " transitions but the checkpoint is named for " +
         std::to_string(named));
  }
  if (state.timestep != replay.total_pushed()) {
    fail("says " + std::to_string(state.timestep) + " transitions but " + kReplay + " has had " +
         std::to_string(replay.total_pushed()) + " pushed");
  }
  const std::int64_t train_steps = ExpectedTrainSteps(state.timestep, e);
  if (state.train_steps != train_steps) {
    fail("says " + std::to_string(state.train_steps) + " gradient steps; " + std::to_string(state.timestep) +
         " transitions make " + std::to_string(train_steps));
  }
  if (state.episodes < 0 || state.lost_episodes < 0) {
    fail("says " + std::to_string(state.episodes) + " episodes and " + std::to_string(state.lost_episodes) +
         " lost ones");
  }
  std::int64_t started = 0;
  std::vector<FrameId> held;
  for (std::size_t s = 0; s < state.slots.size(); ++s) {
    const SlotState& slot = state.slots[s];
    const std::string name = "slot " + std::to_string(s);
    started += slot.episodes_started;
    if (slot.episodes_started < 0) fail(name + " has started " + std::to_string(slot.episodes_started) + " episodes");
    if (slot.needs_reset != (slot.current_frame == kNoFrame)) {
      fail(name + (slot.needs_reset ? " needs a reset but holds frame " : " is in an episode but holds frame ") +
           std::to_string(slot.current_frame));
    }
    if (slot.current_frame != kNoFrame) held.push_back(slot.current_frame);
    if (static_cast<std::int64_t>(slot.episode_actions.size()) != slot.episode_steps) {
      fail(name + " has " + std::to_string(slot.episode_actions.size()) + " actions for " +
           std::to_string(slot.episode_steps) + " steps");
    }
    for (std::size_t i = 0; i < slot.episode_actions.size(); ++i) {
      const int action = slot.episode_actions[i];
      if (action < 0 || action >= e.num_actions) {
        fail(name + " action " + std::to_string(i) + " is " + std::to_string(action) + ", outside [0, " +
             std::to_string(e.num_actions) + ")");
      }
    }
    if (!slot.needs_reset && slot.episode_seed != EpisodeSeed(e.run_seed, static_cast<int>(s), slot.episodes_started)) {
      fail(name + " episode seed " + std::to_string(slot.episode_seed) + " is not the seed of its episode " +
           std::to_string(slot.episodes_started) + " in a run with seed " + std::to_string(e.run_seed));
    }
  }
  if (started != state.episodes + state.lost_episodes) {
    fail("slots have started " + std::to_string(started) + " episodes, not " + std::to_string(state.episodes) +
         " finished + " + std::to_string(state.lost_episodes) + " lost");
  }
  std::sort(held.begin(), held.end());
  const std::vector<FrameId> outside = replay.FramesHeldOutside();
  if (held != outside) {
    auto list = [](const std::vector<FrameId>& ids) {
      std::string text;
      for (FrameId id : ids) text += (text.empty() ? "" : ",") + std::to_string(id);
      return "[" + text + "]";
    };
    fail("slots hold frames " + list(held) + " but " + kReplay + " has frames " + list(outside) +
         " held outside its transitions");
  }
  for (int i = 0; i < replay.size(); ++i) {
    const int action = replay.transition(i).action;
    if (action >= e.num_actions) {
      throw CorruptCheckpointError(dir.string(), kReplay,
                                   "transition " + std::to_string(i) + " has action " + std::to_string(action) +
                                       ", outside [0, " + std::to_string(e.num_actions) + ")");
    }
  }
}

}  // namespace

CorruptCheckpointError::CorruptCheckpointError(const std::string& checkpoint, const std::string& file,
                                               const std::string& what)
    : std::runtime_error("checkpoint '" + checkpoint + "': " + file + " " + what), file_(file) {}

void SaveCheckpoint(const std::string& checkpoints_dir, const DqnAgent& agent, const ReplayBuffer& replay,
                    const TrainingState& state, const std::string& config_yaml) {
  const std::string name = CheckpointName(state.timestep);
  const fs::path root(checkpoints_dir);
  const fs::path final_dir = root / name;
  const fs::path temp_dir = root / (name + ".tmp");
  fs::create_directories(root);
  fs::remove_all(temp_dir);
  fs::create_directories(temp_dir);
  agent.Save(temp_dir.string());
  {
    std::ofstream out(temp_dir / kReplay, std::ios::binary);
    replay.Save(out);
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + (temp_dir / kReplay).string() + "'");
  }
  WritePlainFile(temp_dir / kState, TrainingStateToJson(state));
  WritePlainFile(temp_dir / "config.yml", config_yaml);
  nlohmann::json manifest;
  manifest["format_version"] = kCheckpointFormatVersion;
  manifest["timestep"] = state.timestep;
  for (const std::string& file : CheckpointFiles()) {
    const std::string path = (temp_dir / file).string();
    files::SyncPath(path);
    const FileDigest digest = DigestFile(path);
    manifest["files"][file] = {{"bytes", digest.bytes}, {"crc32c", Hex(digest.crc32c)}};
  }
  files::WriteFileAtomically((temp_dir / kManifest).string(), manifest.dump(1));  // also fsyncs the folder
  fs::remove_all(final_dir);
  fs::rename(temp_dir, final_dir);
  files::SyncPath(root);
  files::WriteFileAtomically((root / "latest").string(), name + "\n");
  // Keep this checkpoint and the newest one before it; anything newer is from a timeline this
  // run abandoned when it fell back from a corrupt checkpoint.
  bool kept_previous = false;
  for (const std::string& path : ListCheckpoints(checkpoints_dir)) {
    const std::int64_t number = CheckpointNumber(fs::path(path).filename().string());
    if (number == state.timestep) continue;
    if (number < state.timestep && !kept_previous) {
      kept_previous = true;
      continue;
    }
    fs::remove_all(path);
  }
  for (const auto& entry : fs::directory_iterator(root)) {
    const std::string file = entry.path().filename().string();
    if (entry.is_directory() && file.size() > 4 && file.compare(file.size() - 4, 4, ".tmp") == 0) {
      fs::remove_all(entry.path());
    }
  }
}

std::vector<std::string> ListCheckpoints(const std::string& checkpoints_dir) {
  std::vector<std::pair<std::int64_t, std::string>> found;
  if (!fs::is_directory(checkpoints_dir)) return {};
  for (const auto& entry : fs::directory_iterator(checkpoints_dir)) {
    const std::int64_t number = CheckpointNumber(entry.path().filename().string());
    if (entry.is_directory() && number >= 0) found.emplace_back(number, entry.path().string());
  }
  std::sort(found.begin(), found.end(), std::greater<>());
  std::vector<std::string> paths;
  for (auto& item : found) paths.push_back(std::move(item.second));
  return paths;
}

TrainingState LoadCheckpoint(const std::string& checkpoint_path, const CheckpointExpectations& expected,
                             DqnAgent& agent, ReplayBuffer& replay) {
  const fs::path dir(checkpoint_path);
  VerifyManifest(dir);  // before anything is parsed: a flipped byte stops here
  TrainingState state;
  try {
    std::ifstream in(dir / kState);
    std::stringstream text;
    text << in.rdbuf();
    state = TrainingStateFromJson(text.str());
  } catch (const std::runtime_error& error) {
    throw CorruptCheckpointError(checkpoint_path, kState, error.what());
  }
  if (static_cast<int>(state.slots.size()) != expected.num_slots) {
    throw std::runtime_error(
        "checkpoint " + checkpoint_path + " was written with " + std::to_string(state.slots.size()) +
        " environment instances; resume with the same number (got " + std::to_string(expected.num_slots) + ")");
  }
  try {
    agent.Load(checkpoint_path);
  } catch (const std::runtime_error& error) {
    throw CorruptCheckpointError(checkpoint_path, "online_network.pt, target_network.pt or optimizer.pt", error.what());
  }
  std::ifstream replay_in(dir / kReplay, std::ios::binary);
  try {
    replay.Load(replay_in);
  } catch (const std::runtime_error& error) {
    throw CorruptCheckpointError(checkpoint_path, kReplay, error.what());
  }
  CheckState(dir, state, expected, replay);
  return state;
}

LoadedCheckpoint LoadNewestUsableCheckpoint(const std::string& checkpoints_dir, const CheckpointExpectations& expected,
                                            DqnAgent& agent, ReplayBuffer& replay) {
  const std::vector<std::string> candidates = ListCheckpoints(checkpoints_dir);
  if (candidates.empty()) throw std::runtime_error("no checkpoint in " + checkpoints_dir);
  LoadedCheckpoint loaded;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    try {
      loaded.state = LoadCheckpoint(candidates[i], expected, agent, replay);
      loaded.path = candidates[i];
      return loaded;
    } catch (const CorruptCheckpointError& error) {
      loaded.rejected.push_back(error.what());
      if (i + 1 < candidates.size()) {
        spdlog::warn("{}; falling back to the previous checkpoint {}", error.what(), candidates[i + 1]);
      } else {
        spdlog::error("{}; there is no previous checkpoint to fall back to", error.what());
      }
    }
  }
  std::string reasons;
  for (const std::string& reason : loaded.rejected) reasons += "\n  " + reason;
  throw std::runtime_error("no usable checkpoint in " + checkpoints_dir + ":" + reasons);
}

}  // namespace sam::learner

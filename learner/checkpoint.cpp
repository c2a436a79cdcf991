#include "learner/checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sam::learner {
namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + temp + "'");
  }
  fs::rename(temp, path);
}

void SaveCheckpoint(const std::string& checkpoints_dir, const DqnAgent& agent, const ReplayBuffer& replay,
                    const TrainingState& state, const std::string& config_yaml) {
  char name[64];
  std::snprintf(name, sizeof(name), "checkpoint_%08lld", static_cast<long long>(state.timestep));
  const fs::path root(checkpoints_dir);
  const fs::path final_dir = root / name;
  const fs::path temp_dir = root / (std::string(name) + ".tmp");
  fs::create_directories(root);
  fs::remove_all(temp_dir);
  fs::create_directories(temp_dir);
  agent.Save(temp_dir.string());
  {
    std::ofstream out(temp_dir / "replay_buffer.bin", std::ios::binary);
    replay.Save(out);
    out.flush();
    if (!out) throw std::runtime_error("cannot write '" + (temp_dir / "replay_buffer.bin").string() + "'");
  }
  WriteFileAtomically((temp_dir / "state.json").string(), TrainingStateToJson(state));
  WriteFileAtomically((temp_dir / "config.yml").string(), config_yaml);
  fs::remove_all(final_dir);
  fs::rename(temp_dir, final_dir);
  const std::optional<std::string> previous = LatestCheckpoint(checkpoints_dir);
  WriteFileAtomically((root / "latest").string(), std::string(name) + "\n");
  if (previous && fs::path(*previous).filename() != name) fs::remove_all(*previous);
}

std::optional<std::string> LatestCheckpoint(const std::string& checkpoints_dir) {
  std::ifstream in(fs::path(checkpoints_dir) / "latest");
  std::string name;
  if (!in || !std::getline(in, name) || name.empty()) return std::nullopt;
  const fs::path path = fs::path(checkpoints_dir) / name;
  if (!fs::exists(path / "state.json")) return std::nullopt;
  return path.string();
}

TrainingState LoadCheckpoint(const std::string& checkpoint_path, DqnAgent& agent, ReplayBuffer& replay) {
  const fs::path dir(checkpoint_path);
  std::ifstream state_in(dir / "state.json");
  if (!state_in) throw std::runtime_error("checkpoint '" + checkpoint_path + "' has no state.json");
  std::stringstream text;
  text << state_in.rdbuf();
  TrainingState state = TrainingStateFromJson(text.str());
  agent.Load(checkpoint_path);
  std::ifstream replay_in(dir / "replay_buffer.bin", std::ios::binary);
  if (!replay_in) throw std::runtime_error("checkpoint '" + checkpoint_path + "' has no replay_buffer.bin");
  try {
    replay.Load(replay_in);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error("checkpoint '" + checkpoint_path + "': " + error.what());
  }
  return state;
}

}  // namespace sam::learner

// Training against real sam_env_server processes: a 300-transition run completes and writes
// its outputs; a server killed mid-run (and restarted on its port) is survived.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "learner/config/config_loading.h"
#include "learner/training/trainer.h"
#include "learner/vector_env/vector_env.h"
#include "server/harness/server_process.h"
#include "tests/learner/training/tiny_run.h"
#include "tests/server/test_time.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

LearnerConfig RemoteConfig(int total_timesteps) {
  ConfigSources sources;
  sources.env_name = "SmallEmpty";
  sources.overrides = {
      "network=small",     "learning_starts=100",       "total_timesteps=" + std::to_string(total_timesteps),
      "batch_size=4",      "replay_buffer_size=500",    "checkpoint_freq=100",
      "log_freq_steps=10", "exploration_timesteps=100", "inactivity_cutoff=25"};
  return LoadConfig(sources);
}

// A run on `servers` in a fresh temporary folder `name`, CPU, no progress line.
TrainerOptions RemoteOptions(const std::string& name, std::vector<std::string> servers, int envs_per_server = 1) {
  TrainerOptions options;
  options.config = RemoteConfig(200);
  options.out_dir = (fs::temp_directory_path() / name).string();
  fs::remove_all(options.out_dir);
  options.device = "cpu";
  options.show_progress = false;
  options.servers = std::move(servers);
  options.envs_per_server = envs_per_server;
  return options;
}

struct EpisodeRows {
  std::int64_t finished = 0, lost = 0, steps = 0;
};

EpisodeRows ReadEpisodeRows(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "timestep,episode,cubes,reward,distance_m,steps,wall_s,lost");
  EpisodeRows rows;
  while (std::getline(in, line)) {
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    if (values.size() != 8) {
      ADD_FAILURE() << "episodes.csv row '" << line << "'";
      continue;
    }
    rows.steps += static_cast<std::int64_t>(values[5]);
    (values[7] == 1.0 ? rows.lost : rows.finished) += 1;
  }
  return rows;
}

TEST(RemoteTraining, ThreeHundredTransitionsAgainstARealServer) {
  service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--max-envs", "4"});
  const TrainerOptions options = RemoteOptions("sam_remote_training", {server.address()}, 2);
  const TrainerResult result = Train(options);
  EXPECT_EQ(result.transitions, 300);
  EXPECT_EQ(result.lost_episodes, 0);
  EXPECT_GT(result.transitions_per_slot[0], 0);
  EXPECT_GT(result.transitions_per_slot[1], 0);
  const fs::path out(options.out_dir);
  EXPECT_TRUE(fs::exists(out / "policy.pt"));
  EXPECT_TRUE(fs::exists(out / "success"));
  EXPECT_EQ(CountLines(out / "steps.csv"), 1 + 30);
}

// A sam_env_server on a fixed loopback port, so that a restarted one has the same address.
class FixedPortServer {
 public:
  // Starts the server again while it exits at once (the port can stay unavailable for a moment
  // after the previous one was killed), for at most 60 s; a server that never listens is killed,
  // so that no child outlives the test holding its output open.
  explicit FixedPortServer(int port) : port_(port) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    Spawn();
    while (!Accepting()) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) Spawn();
      if (std::chrono::steady_clock::now() > deadline) {
        Kill();
        throw std::runtime_error("sam_env_server did not listen on port " + std::to_string(port_) + " within 60 s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ~FixedPortServer() { Kill(); }
  void Kill() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }

 private:
  void Spawn() {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string port_text = std::to_string(port_);
      execl(SAM_ENV_SERVER_BINARY, SAM_ENV_SERVER_BINARY, "--host", "127.0.0.1", "--port", port_text.c_str(),
            "--log-level", "warn", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  bool Accepting() const {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port_));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
    close(fd);
    return ok;
  }
  int port_;
  pid_t pid_ = -1;
};

TEST(RemoteTraining, AServerThatDiesAndRestartsIsSurvived) {
  const int port = service::FreeLoopbackPort();
  auto doomed = std::make_unique<FixedPortServer>(port);
  service::ServerProcess steady(SAM_ENV_SERVER_BINARY, {});
  const TrainerOptions options = RemoteOptions("sam_remote_kill", {doomed->address(), steady.address()});
  auto training = std::async(std::launch::async, [&] { return Train(options); });
  // Kill the first server (SIGKILL: no goodbye) once some transitions are stored.
  const fs::path steps = fs::path(options.out_dir) / "steps.csv";
  while (CountLines(steps) < 1 + 6) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::int64_t before_kill_lines = CountLines(steps);
  doomed->Kill();
  // The run goes on on the other server while the first is down: more rows, not a wait.
  ASSERT_TRUE(sam::testing::PollUntil([&] { return CountLines(steps) >= before_kill_lines + 2; }, 12000))
      << "no transitions while a server was down";
  doomed = std::make_unique<FixedPortServer>(port);  // same address: the lost slot reconnects
  const TrainerResult result = training.get();
  EXPECT_EQ(result.transitions, 300);  // every transition stored; the run went on
  EXPECT_GE(result.lost_episodes, 1);
  EXPECT_GT(result.transitions_per_slot[1], 0);
  EXPECT_GT(before_kill_lines, 1);
  EXPECT_TRUE(fs::exists(fs::path(options.out_dir) / "success"));
  // The episode cut short is in episodes.csv, marked lost, so every transition is accounted for.
  const EpisodeRows rows = ReadEpisodeRows(fs::path(options.out_dir) / "episodes.csv");
  EXPECT_EQ(rows.lost, result.lost_episodes);
  EXPECT_EQ(rows.finished, result.episodes);
  EXPECT_EQ(rows.steps + result.steps_in_progress, result.transitions);
}

TEST(RemoteTraining, ResumeTrainsOnTheServersTheRunStartedOn) {
  service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--max-envs", "8"});
  TrainerOptions options = RemoteOptions("sam_remote_resume", {server.address()}, 2);
  options.stop_after_transitions = 100;
  EXPECT_EQ(Train(options).environments, "1 server(s) x 2 instance(s)");
  // --resume without --servers: the run's own servers (from environments.json), not 2 in-process.
  TrainerOptions resumed = options;
  resumed.servers.clear();
  resumed.envs_per_server = 1;
  resumed.resume = true;
  resumed.num_envs = 2;
  resumed.stop_after_transitions = 104;
  const TrainerResult on_servers = Train(resumed);
  EXPECT_EQ(on_servers.environments, "1 server(s) x 2 instance(s)");
  EXPECT_EQ(on_servers.transitions, 104);
  // Told otherwise, it trains where it is told.
  resumed.override_environments = true;
  const TrainerResult in_process = Train(resumed);
  EXPECT_EQ(in_process.environments, "2 in-process instance(s)");
  EXPECT_EQ(fs::path(in_process.resumed_from).filename(), "checkpoint_00000100");
}

// A server that comes back is used again within about a second: the retry delay stops doubling
// at kMaxRetryDelay, and each attempt opens a fresh channel (gRPC's own backoff grows further).
TEST(RemoteVectorEnv, ReconnectsWithinAboutASecondOfTheServerComingBack) {
  const int port = service::FreeLoopbackPort();
  auto server = std::make_unique<FixedPortServer>(port);
  auto env = MakeRemoteVectorEnv(RemoteConfig(10).env, {server->address()}, 1);
  ASSERT_TRUE(env->Run({{0, SlotCommand::Kind::kReset, 0, 1}})[0].ok);
  server->Kill();
  const auto lost_at = std::chrono::steady_clock::now();
  EXPECT_FALSE(env->Run({{0, SlotCommand::Kind::kStep, 0, 0}})[0].ok);
  // Down for 4 s: retries doubling without a cap would next come 7.75 s after the loss.
  auto keep_trying_until = [&](std::chrono::steady_clock::time_point until) {
    while (std::chrono::steady_clock::now() < until) {
      if (env->Run({{0, SlotCommand::Kind::kReset, 0, 1}})[0].ok) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  EXPECT_FALSE(keep_trying_until(lost_at + std::chrono::seconds(4)));
  server = std::make_unique<FixedPortServer>(port);  // returns once the port accepts
  const auto back_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(keep_trying_until(back_at + std::chrono::seconds(20)));
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - back_at).count();
  // At most one ~1 s delay plus the CreateEnv and Reset calls (seconds more on a loaded machine;
  // delays doubling without a cap, over one channel with gRPC's own backoff, made it 12 s).
  EXPECT_LT(waited, 2.5) << "the server was back " << waited << " s before the instance was recreated";
}

}  // namespace
}  // namespace sam::learner

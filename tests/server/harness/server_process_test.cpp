// The real sam_env_server binary: --help explains every flag, a bad flag value fails to
// start with a message and exit code 2 (docs/ERRORS.md), and SIGTERM mid-stepping finishes
// in-flight steps and exits 0.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "server/harness/server_process.h"
#include "tests/server/test_server.h"

#ifndef SAM_ENV_SERVER_BINARY
#error "SAM_ENV_SERVER_BINARY must name the sam_env_server executable"
#endif

namespace sam::testing {
namespace {

std::string RunAndCapture(const std::string& command, int* exit_status) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  while (pipe && fgets(buffer, sizeof(buffer), pipe)) output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  *exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

TEST(ServerProcess, HelpExplainsEveryFlag) {
  int status = -1;
  const std::string help = RunAndCapture(std::string(SAM_ENV_SERVER_BINARY) + " --help", &status);
  EXPECT_EQ(status, 0);
  for (const char* flag : {"--port", "--host", "--env", "--max-envs", "--threads", "--idle-timeout", "--token",
                           "--tls-cert", "--tls-key", "--log-level", "--stats-interval"}) {
    EXPECT_NE(help.find(flag), std::string::npos) << flag << " missing from:\n" << help;
  }
}

TEST(ServerProcess, UnknownDefaultEnvFailsToStartWithTheName) {
  int status = 0;
  const std::string output = RunAndCapture(std::string(SAM_ENV_SERVER_BINARY) + " --port 0 --env NoSuchRoom", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(output.find("NoSuchRoom"), std::string::npos) << output;
}

TEST(ServerProcess, AnUnknownFlagExitsTwoNamingIt) {
  int status = 0;
  const std::string output = RunAndCapture(std::string(SAM_ENV_SERVER_BINARY) + " --no-such-flag", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(output.find("--no-such-flag"), std::string::npos) << output;
}

TEST(ServerProcess, AThreadQuotaTheServerCannotUseIsABadFlag) {
  int status = 0;
  const std::string output = RunAndCapture(std::string(SAM_ENV_SERVER_BINARY) + " --port 0 --max-threads 2", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(output.find("0 (automatic) or in [4, 100000]"), std::string::npos) << output;
}

// A duration of nan or 1e300 seconds would be undefined behaviour once converted to milliseconds.
TEST(ServerProcess, ADurationFlagThatIsNotAFiniteNumberInRangeIsABadFlag) {
  for (const std::string flag :
       {"--idle-timeout nan", "--idle-timeout 1e300", "--stats-interval inf", "--stats-interval -1"}) {
    int status = 0;
    const std::string output = RunAndCapture(std::string(SAM_ENV_SERVER_BINARY) + " --port 0 " + flag, &status);
    EXPECT_EQ(status, 2) << flag;
    EXPECT_NE(output.find("is not a finite number in [0, 1e+07]"), std::string::npos) << flag << ": " << output;
  }
}

// The images set SAM_HOST/SAM_PORT as defaults; a flag on the command line must still win.
TEST(ServerProcess, SamHostAndSamPortAreDefaults) {
  int status = -1;
  // SAM_PORT=0: any free port, so the ready line differs from the built-in default 50051.
  const std::string output = RunAndCapture("SAM_HOST=127.0.0.1 SAM_PORT=0 timeout -s TERM 5 " +
                                               std::string(SAM_ENV_SERVER_BINARY) + " --stats-interval 0",
                                           &status);
  EXPECT_NE(output.find("ready on 127.0.0.1:"), std::string::npos) << output;
  EXPECT_EQ(output.find("ready on 127.0.0.1:50051"), std::string::npos) << output;
  // An invalid SAM_PORT is checked like the flag.
  const std::string bad = RunAndCapture("SAM_PORT=70000 " + std::string(SAM_ENV_SERVER_BINARY), &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(bad.find("--port"), std::string::npos) << bad;
}

TEST(ServerProcess, FlagsBeatSamHostAndSamPort) {
  // ServerProcess passes --host 127.0.0.1 --port 0; the environment names values that cannot start.
  setenv("SAM_HOST", "256.0.0.1", 1);
  setenv("SAM_PORT", "70000", 1);
  std::string address;
  try {
    service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--stats-interval", "0"});
    address = server.address();
    EXPECT_EQ(server.Stop(20.0), 0);
  } catch (const std::exception& error) {
    ADD_FAILURE() << error.what();
  }
  unsetenv("SAM_HOST");
  unsetenv("SAM_PORT");
  EXPECT_EQ(address.rfind("127.0.0.1:", 0), 0u) << address;
}

TEST(ServerProcess, SigtermFinishesInFlightStepsAndExitsZero) {
  service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--threads", "2", "--stats-interval", "0"});
  client::EnvClientOptions options;
  options.address = server.address();
  auto client = std::make_shared<client::EnvClient>(options);
  client->Connect();

  std::atomic<int> steps_done{0};
  std::atomic<bool> bad_error{false};
  std::vector<std::thread> steppers;
  for (int k = 0; k < 2; ++k) {
    steppers.emplace_back([&, k] {
      try {
        const auto created = client->CreateEnv({"SmallEmpty", {}, static_cast<std::uint64_t>(k)});
        client->Reset(created.env_id, static_cast<std::uint64_t>(k));
        for (;;) {
          const sim::StepResult result = client->Step(created.env_id, 4000 + k);
          ++steps_done;
          if (result.info.done) client->Reset(created.env_id);
        }
      } catch (const client::EnvClientError& error) {
        // After SIGTERM: UNAVAILABLE (no new work), NOT_FOUND (instances closed) or CANCELLED
        // (a call that reached the server as it closed). env_server_shutdown_test.cpp checks
        // that no step that ran was lost.
        if (error.code() != client::RpcCode::kUnavailable && error.code() != client::RpcCode::kNotFound &&
            error.code() != client::RpcCode::kCancelled) {
          bad_error = true;
          ADD_FAILURE() << error.what();
        }
      }
    });
  }
  while (steps_done < 10) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(server.Stop(20.0), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  for (auto& thread : steppers) thread.join();
  EXPECT_FALSE(bad_error);
}

TEST(ServerProcess, SigintClosesInstancesAndExitsZero) {
  service::ServerProcess server(SAM_ENV_SERVER_BINARY, {"--stats-interval", "0"});
  client::EnvClientOptions options;
  options.address = server.address();
  client::EnvClient client(options);
  const auto created = client.CreateEnv({"SmallEmpty", {}, 1});
  client.Reset(created.env_id, 1);
  client.Step(created.env_id, 4000);
  // The client's connection stays open and idle: shutdown must not wait for it to go away.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(server.Stop(20.0, SIGINT), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

}  // namespace
}  // namespace sam::testing

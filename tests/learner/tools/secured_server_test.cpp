// sam_learner and sam_eval against a real sam_env_server that needs a token and serves TLS with
// a self-signed certificate made by openssl at test time: --token-file or $SAM_TOKEN,
// --tls-root-cert and --tls-server-name, and clear errors for a wrong, missing or empty token.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "learner/vector_env/vector_env.h"
#include "server/harness/server_process.h"

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class SecuredServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("sam_secured_learner_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    // The certificate names "localhost" only: connecting to 127.0.0.1 needs --tls-server-name.
    const std::string command =
        "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
        "-addext subjectAltName=DNS:localhost -keyout " +
        (*dir_ / "key.pem").string() + " -out " + (*dir_ / "cert.pem").string() + " 2>/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << "openssl is needed to make the test certificate";
    std::ofstream(*dir_ / "token") << "s3cret-token\n";
    server_ =
        new service::ServerProcess(SAM_ENV_SERVER_BINARY,
                                   {"--token", "s3cret-token", "--tls-cert", (*dir_ / "cert.pem").string(), "--tls-key",
                                    (*dir_ / "key.pem").string(), "--max-envs", "8", "--log-level", "warn"});
  }
  static void TearDownTestSuite() {
    delete server_;
    fs::remove_all(*dir_);
    delete dir_;
  }

  // Runs `command` with stdout and stderr into files; returns the exit status.
  static int Run(const std::string& command, const std::string& name, std::string* output) {
    const fs::path log = *dir_ / (name + ".log");
    const int status = std::system((command + " > " + log.string() + " 2>&1").c_str());
    *output = ReadText(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  static std::string LearnerCommand(const std::string& out, const std::string& security) {
    return std::string(SAM_LEARNER_BINARY) +
           " --env SmallEmpty --set network=small --set learning_starts=4 --set total_timesteps=6"
           " --set batch_size=2 --set replay_buffer_size=32 --set checkpoint_freq=5 --set inactivity_cutoff=4"
           " --device cpu --no-progress --out " +
           (*dir_ / out).string() + " --servers " + server_->address() + " " + security;
  }

  static std::string Tls() {
    return "--tls-root-cert " + (*dir_ / "cert.pem").string() + " --tls-server-name localhost";
  }

  static fs::path* dir_;
  static service::ServerProcess* server_;
};

fs::path* SecuredServer::dir_ = nullptr;
service::ServerProcess* SecuredServer::server_ = nullptr;

TEST_F(SecuredServer, TheLearnerTrainsWithATokenFileAndTls) {
  std::string output;
  ASSERT_EQ(Run("env -u SAM_TOKEN " + LearnerCommand("run", "--token-file " + (*dir_ / "token").string() + " " + Tls()),
                "learner", &output),
            0)
      << output;
  EXPECT_TRUE(fs::exists(*dir_ / "run" / "success")) << output;
  // The run keeps how it reached its servers (never the token itself) for --resume.
  const std::string environments = ReadText(*dir_ / "run" / "environments.json");
  EXPECT_NE(environments.find("\"tls_server_name\": \"localhost\""), std::string::npos) << environments;
  EXPECT_EQ(environments.find("s3cret"), std::string::npos) << environments;
}

TEST_F(SecuredServer, EvaluationTakesTheTokenFromTheEnvironment) {
  std::string output;
  const std::string command = "SAM_TOKEN=s3cret-token " + std::string(SAM_EVAL_BINARY) +
                              " --random --env SmallEmpty --set inactivity_cutoff=4 --episodes 2 --out " +
                              (*dir_ / "eval").string() + " --servers " + server_->address() + " " + Tls();
  ASSERT_EQ(Run(command, "eval", &output), 0) << output;
  EXPECT_TRUE(fs::exists(*dir_ / "eval" / "eval.json")) << output;
}

TEST_F(SecuredServer, AWrongMissingOrEmptyTokenIsAClearError) {
  std::string output;
  std::ofstream(*dir_ / "wrong_token") << "s3cret-tokem";
  EXPECT_NE(Run("env -u SAM_TOKEN " +
                    LearnerCommand("wrong", "--token-file " + (*dir_ / "wrong_token").string() + " " + Tls()),
                "wrong", &output),
            0);
  EXPECT_NE(output.find("UNAUTHENTICATED"), std::string::npos) << output;

  EXPECT_NE(Run("env -u SAM_TOKEN " + LearnerCommand("none", Tls()), "none", &output), 0);
  EXPECT_NE(output.find("UNAUTHENTICATED"), std::string::npos) << output;

  const std::string missing = (*dir_ / "no-such-token").string();
  EXPECT_EQ(Run(LearnerCommand("missing", "--token-file " + missing + " " + Tls()), "missing", &output), 2)
      << "a bad flag exits 2 (docs/ERRORS.md)";
  EXPECT_NE(output.find(missing), std::string::npos) << output;

  std::ofstream(*dir_ / "empty") << " \n";
  const std::string empty = (*dir_ / "empty").string();
  EXPECT_EQ(Run(std::string(SAM_EVAL_BINARY) + " --random --servers " + server_->address() + " --token-file " + empty +
                    " " + Tls(),
                "empty", &output),
            2);
  EXPECT_NE(output.find(empty), std::string::npos) << output;
  EXPECT_NE(output.find("holds no token"), std::string::npos) << output;
}

TEST_F(SecuredServer, PlaintextOrAnUntrustedCertificateDoesNotConnect) {
  std::string output;
  EXPECT_NE(Run("SAM_TOKEN=s3cret-token " + LearnerCommand("plaintext", ""), "plaintext", &output), 0);
  EXPECT_NE(output.find(server_->address()), std::string::npos) << output;
  // Without the server-name override the certificate (for "localhost") does not match 127.0.0.1.
  EXPECT_NE(Run("SAM_TOKEN=s3cret-token " +
                    LearnerCommand("wrong_name", "--tls-root-cert " + (*dir_ / "cert.pem").string()),
                "wrong_name", &output),
            0);
  const std::string unreadable = (*dir_ / "no-such-cert.pem").string();
  EXPECT_EQ(Run("SAM_TOKEN=s3cret-token " + LearnerCommand("no_cert", "--tls-root-cert " + unreadable), "no_cert",
                &output),
            2);
  EXPECT_NE(output.find(unreadable), std::string::npos) << output;
}

}  // namespace
}  // namespace sam::learner

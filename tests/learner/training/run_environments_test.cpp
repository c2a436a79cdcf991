// <run>/environments.json: what --resume trains on when it is not told otherwise.
#include "learner/training/run_environments.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace sam::learner {
namespace {

namespace fs = std::filesystem;

fs::path WriteFile(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << text;
  return path;
}

TEST(RunEnvironments, AResumeUsesTheRunsServersTlsAndCallTimeout) {
  TrainerOptions started;
  started.servers = {"10.0.0.5:50052", "10.0.0.6:50052"};
  started.envs_per_server = 3;
  started.connection.token = "never-written";
  started.connection.use_tls = true;
  started.connection.tls_server_name = "bridge";
  started.connection.call_timeout_s = 120.0;
  const std::string json = EnvironmentsToJson(started);
  EXPECT_EQ(json.find("never-written"), std::string::npos) << "the token itself is never written";
  const fs::path file = WriteFile("sam_run_environments", json);

  TrainerOptions resumed;
  resumed.connection.token = "given-again";
  UseRunEnvironments(file, resumed);
  EXPECT_EQ(resumed.servers, started.servers);
  EXPECT_EQ(resumed.envs_per_server, 3);
  EXPECT_TRUE(resumed.connection.use_tls);
  EXPECT_EQ(resumed.connection.tls_server_name, "bridge");
  ASSERT_TRUE(resumed.connection.call_timeout_s.has_value());
  EXPECT_DOUBLE_EQ(*resumed.connection.call_timeout_s, 120.0);

  TrainerOptions told_otherwise;
  told_otherwise.connection.token = "given-again";
  told_otherwise.connection.call_timeout_s = 300.0;
  UseRunEnvironments(file, told_otherwise);
  EXPECT_DOUBLE_EQ(*told_otherwise.connection.call_timeout_s, 300.0) << "a --call-timeout given now wins";

  TrainerOptions no_token;
  EXPECT_THROW(UseRunEnvironments(file, no_token), std::invalid_argument);
  fs::remove(file);
}

TEST(RunEnvironments, AFileFromBeforeCallTimeoutsKeepsTheDefault) {
  const fs::path file = WriteFile("sam_run_environments_old",
                                  R"({"servers": ["a:1"], "envs_per_server": 1, "token": false, "tls": false,
                                      "tls_root_cert": "", "tls_server_name": ""})");
  TrainerOptions resumed;
  UseRunEnvironments(file, resumed);
  EXPECT_EQ(resumed.servers, (std::vector<std::string>{"a:1"}));
  EXPECT_FALSE(resumed.connection.call_timeout_s.has_value());
  fs::remove(file);
}

TEST(RunEnvironments, AMalformedFileIsAnErrorNamingIt) {
  const std::string server_fields = R"("envs_per_server": 1, "token": false, "tls": false, "tls_root_cert": "",
                                       "tls_server_name": "")";
  for (const std::string& text : {std::string(R"({"servers": "not a list"})"),
                                  R"({"servers": ["a:1"], "call_timeout_s": -3, )" + server_fields + "}",
                                  R"({"servers": ["a:1"], "call_timeout_s": null, )" + server_fields + "}"}) {
    const fs::path file = WriteFile("sam_run_environments_bad", text);
    TrainerOptions resumed;
    try {
      UseRunEnvironments(file, resumed);
      ADD_FAILURE() << "a malformed environments.json was accepted: " << text;
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
    }
    fs::remove(file);
  }
}

}  // namespace
}  // namespace sam::learner

#include "learner/training/run_environments.h"

#include <fstream>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

namespace sam::learner {
namespace fs = std::filesystem;

std::string EnvironmentsToJson(const TrainerOptions& options) {
  nlohmann::json json;
  if (options.servers.empty()) {
    json["in_process_instances"] = options.num_envs;
  } else {
    json["servers"] = options.servers;
    json["envs_per_server"] = options.envs_per_server;
    json["token"] = !options.connection.token.empty();
    json["tls"] = options.connection.use_tls;
    json["tls_root_cert"] = options.connection.tls_root_cert_path;
    json["tls_server_name"] = options.connection.tls_server_name;
    if (options.connection.call_timeout_s) json["call_timeout_s"] = *options.connection.call_timeout_s;
  }
  return json.dump(1) + "\n";
}

void UseRunEnvironments(const fs::path& file, TrainerOptions& options) {
  std::ifstream in(file);
  if (!in) {
    spdlog::warn("--resume: {} is missing; training on the environments given now", file.string());
    return;
  }
  try {
    const nlohmann::json json = nlohmann::json::parse(in);
    if (json.contains("in_process_instances")) {
      options.servers.clear();
      options.num_envs = json.at("in_process_instances");
      return;
    }
    options.servers = json.at("servers").get<std::vector<std::string>>();
    options.envs_per_server = json.at("envs_per_server");
    ServerConnection& connection = options.connection;
    connection.use_tls = connection.use_tls || json.at("tls").get<bool>();
    if (connection.tls_root_cert_path.empty()) connection.tls_root_cert_path = json.at("tls_root_cert");
    if (connection.tls_server_name.empty()) connection.tls_server_name = json.at("tls_server_name");
    if (!connection.call_timeout_s && json.contains("call_timeout_s")) {
      const double seconds = json.at("call_timeout_s").get<double>();
      if (!(seconds >= kMinCallTimeout_s && seconds <= kMaxCallTimeout_s)) {
        throw std::runtime_error("--resume: " + file.string() + " has call_timeout_s " + std::to_string(seconds) +
                                 ", outside [0.1, 86400]");
      }
      connection.call_timeout_s = seconds;
    }
    if (json.at("token").get<bool>() && connection.token.empty()) {
      throw std::invalid_argument("--resume: the run trained on servers that need a token (" + file.string() +
                                  "); give it with --token-file or SAM_TOKEN");
    }
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error("--resume: " + file.string() + " is malformed: " + error.what());
  }
}

}  // namespace sam::learner

// sam_viewer: watch and drive one instance of any sam.v1 server in a browser. Flags only; the
// session is viewer/viewer_session.h, the HTTP side viewer/viewer_http.h.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <thread>

#include "learner/q_networks/torchscript_policy.h"
#include "learner/vector_env/server_flags.h"
#include "server/cli/exit_codes.h"
#include "viewer/viewer_http.h"

namespace {
sam::viewer::ViewerHttpServer* g_server = nullptr;
}

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sam_viewer"));  // logs on stderr, results on stdout
  using namespace sam;
  CLI::App app{"Watch and drive one environment of a sam_env_server (or robot bridge) in the browser"};
  std::string server, model, device = "cpu", host = "127.0.0.1";
  int port = 8080;
  int run_interval_ms = 100;
  std::optional<std::uint64_t> seed;
  learner::ConnectionFlags connection_flags;
  viewer::SessionOptions options;
  app.add_option("--server", server, "the environment server, HOST:PORT")->required();
  app.add_option("--env", options.request.env_name, "preset to create (default: the server's --env)");
  app.add_option("--seed", seed, "seed of the first episode");
  app.add_option("--model", model, "policy.pt (TorchScript) for the greedy action, the Q map and running");
  app.add_option("--device", device, "where the model runs: cpu, cuda or auto")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  app.add_option("--host", host, "address the page is served on; 127.0.0.1 = this machine only");
  app.add_option("--port", port, "HTTP port; 0 = any free port (printed in the ready line)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--run-interval", run_interval_ms, "milliseconds between two steps while running")
      ->check(CLI::NonNegativeNumber);
  connection_flags.AddTo(app);
  if (const auto exit_code = sam::cli::ParseFlags(app, argc, argv)) return *exit_code;
  try {
    options.seed = seed;
    options.run_interval = std::chrono::milliseconds(run_interval_ms);
    client::ParseServerAddress(server);  // a --server that is not host:port is bad input (exit 2), not a failed connect
    auto client = std::make_shared<client::EnvClient>(learner::ClientOptionsFor(server, connection_flags.Connection()));
    viewer::ViewerSession session(client, options);
    if (!model.empty()) {
      const auto& spec = session.spec();
      session.SetModel(std::make_unique<learner::TorchScriptPolicy>(model, spec.channels, spec.height, spec.width,
                                                                    device),
                       model);
    }
    viewer::ViewerHttpServer http(session, host, port);
    g_server = &http;
    std::signal(SIGINT, [](int) { g_server->Stop(); });
    std::signal(SIGTERM, [](int) { g_server->Stop(); });
    std::cout << "sam_viewer ready on http://" << host << ":" << http.port() << "/" << std::endl;
    http.Serve();
    g_server = nullptr;
    return cli::kExitSuccess;
  } catch (const client::EnvClientError& error) {
    spdlog::error("{}", error.what());
    // INVALID_ARGUMENT: the server refused --env or the config, which the user can fix.
    return error.code() == client::RpcCode::kInvalidArgument ? cli::kExitBadInput : cli::kExitFailure;
  } catch (const viewer::ViewerError& error) {
    spdlog::error("{}", error.what());
    // INVALID_ARGUMENT: a --model whose actions do not fit the environment.
    return error.code() == "INVALID_ARGUMENT" ? cli::kExitBadInput : cli::kExitFailure;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return cli::ExitCodeFor(error);
  }
}

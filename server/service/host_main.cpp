#include "server/service/host_main.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "server/cli/exit_codes.h"
#include "server/cli/number_checks.h"
#include "server/service/access_tokens.h"

namespace sam::service {

namespace {

// --idle-timeout and --stats-interval: up to 115 days, so that a duration in ms cannot overflow.
constexpr double kMaxFlagSeconds = 1e7;

// SIGINT/SIGTERM write their number to this pipe; the host waits on it. A handler (rather than
// a blocked mask and sigwait) works whichever thread the signal lands on, including threads
// that libraries start with their own signal masks.
int g_stop_pipe[2] = {-1, -1};

extern "C" void OnStopSignal(int signal_number) {
  const unsigned char byte = static_cast<unsigned char>(signal_number);
  const int saved_errno = errno;
  [[maybe_unused]] const ssize_t written = write(g_stop_pipe[1], &byte, 1);
  errno = saved_errno;
}

void InstallStopHandlers() {
  static std::once_flag installed;
  std::call_once(installed, [] {
    if (pipe2(g_stop_pipe, O_CLOEXEC) != 0) throw std::runtime_error("cannot create the stop-signal pipe");
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

int WaitForStopSignal() {
  unsigned char byte = 0;
  while (read(g_stop_pipe[0], &byte, 1) != 1) {
    if (errno != EINTR) return 0;
  }
  return byte;
}

const char* StopSignalName(int signal_number) {
  return signal_number == SIGTERM ? "SIGTERM" : signal_number == SIGINT ? "SIGINT" : "stop";
}

}  // namespace

void AddServerFlags(CLI::App& app, ServerFlags& flags, const std::string& env_help) {
  EnvServerOptions& options = flags.options;
  // --host and --port also read SAM_HOST and SAM_PORT, so an image can set its defaults in the
  // environment and a flag on the command line still replaces them.
  app.add_option("--port", options.port, "TCP port to listen on (0 = any free port, printed at start)")
      ->capture_default_str()
      ->envname("SAM_PORT")
      ->check(CLI::Range(0, 65535));
  app.add_option("--host", options.host,
                 "address to bind; the default serves this machine only, 0.0.0.0 serves every network "
                 "(pair it with --token and TLS)")
      ->capture_default_str()
      ->envname("SAM_HOST");
  app.add_option("--env", options.service.default_env_name, env_help)->capture_default_str();
  app.add_option("--max-envs", options.service.max_envs,
                 "capacity: at most this many instances at once (more: RESOURCE_EXHAUSTED)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", options.service.threads,
                 "worker threads stepping instances in parallel (0 = one per core)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--idle-timeout", flags.idle_timeout_s, "seconds: instances unused this long are closed (0 = never)")
      ->capture_default_str()
      ->check(cli::FiniteRange(0.0, kMaxFlagSeconds));
  auto* token_option =
      app.add_option("--token", options.service.token,
                     "require 'authorization: Bearer <token>' metadata on every Environment call "
                     "(health and reflection stay open for probes). Visible to every local user in the "
                     "process list: prefer --token-file or SAM_TOKEN");
  app.add_option("--token-file", flags.token_file,
                 "file of tokens, one 'NAME TOKEN' per line (or one bare TOKEN): each caller's "
                 "instances can be used only with the token that created them")
      ->check(CLI::ExistingFile)
      ->excludes(token_option);
  app.add_option("--max-streams", options.service.max_streams, "StepStreams open at once (more: RESOURCE_EXHAUSTED)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-threads", options.max_threads,
                 "threads gRPC may use for unary calls, more calls at once get RESOURCE_EXHAUSTED "
                 "(0 = 2 x --max-envs + 16)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) {
            const int value = std::atoi(text.c_str());
            return value == 0 || (value >= 4 && value <= 100000) ? std::string()
                                                                 : "must be 0 (automatic) or in [4, 100000] (gRPC "
                                                                   "needs a few threads to poll)";
          },
          "0 or [4, 100000]"));
  app.add_option("--max-calls-per-connection", options.max_calls_per_connection,
                 "calls one client connection may have open at once (HTTP/2 MAX_CONCURRENT_STREAMS)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--tls-cert", options.tls_cert_path, "PEM certificate chain; with --tls-key serves TLS")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", options.tls_key_path, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--stats-interval", flags.stats_interval_s, "seconds between throughput log lines (0 = never)")
      ->capture_default_str()
      ->check(cli::FiniteRange(0.0, kMaxFlagSeconds));
  app.add_option("--log-level", flags.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

EnvServerOptions ServerOptionsFromFlags(const ServerFlags& flags) {
  // Logs go to stderr; stdout carries only the "ready" line.
  if (!spdlog::get(flags.options.server_name)) {
    spdlog::set_default_logger(spdlog::stderr_color_mt(flags.options.server_name));
  }
  spdlog::set_level(spdlog::level::from_str(flags.log_level));
  EnvServerOptions options = flags.options;
  options.idle_timeout = std::chrono::milliseconds(static_cast<long long>(flags.idle_timeout_s * 1000.0));
  options.stats_interval = std::chrono::milliseconds(static_cast<long long>(flags.stats_interval_s * 1000.0));
  if (!flags.token_file.empty()) {
    options.service.named_tokens = ReadTokenFile(flags.token_file);
  } else if (options.service.token.empty()) {
    if (const char* from_env = std::getenv("SAM_TOKEN"); from_env != nullptr && *from_env != '\0') {
      options.service.token = from_env;
    }
  }
  return options;
}

int ServeUntilStopSignal(const EnvServerOptions& options, std::shared_ptr<InstanceFactory> factory) {
  InstallStopHandlers();
  std::unique_ptr<EnvServer> server;
  try {
    server = std::make_unique<EnvServer>(options, std::move(factory));
  } catch (const std::exception& error) {
    spdlog::critical("cannot start: {}", error.what());
    return cli::ExitCodeFor(error);  // an --env this host does not serve is bad input
  }
  // A line a supervisor (or test) can wait for, with the real port when --port 0.
  std::printf("%s ready on %s\n", options.server_name.c_str(), server->address().c_str());
  std::fflush(stdout);

  const char* cause = StopSignalName(WaitForStopSignal());
  spdlog::info("received {}", cause);
  server->Shutdown(std::chrono::milliseconds(5000), cause);
  server.reset();
  return cli::kExitSuccess;
}

}  // namespace sam::service

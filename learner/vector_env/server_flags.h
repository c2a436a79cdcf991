// The flags of sam_learner, sam_eval and sam_viewer that say which sam_env_servers to use and how
// to reach them: --servers, --envs-per-server, --token-file (or $SAM_TOKEN), --tls, --tls-root-cert,
// --tls-server-name, --call-timeout. The token is never taken on the command line, where `ps` would show it.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "learner/vector_env/server_connection.h"
#include "server/cli/number_checks.h"
#include "server/client/env_client.h"

namespace sam::learner {

// How to reach a server: --token-file (or $SAM_TOKEN), --tls, --tls-root-cert, --tls-server-name,
// --call-timeout.
struct ConnectionFlags {
  std::string token_file;
  bool tls = false;
  std::string tls_root_cert;
  std::string tls_server_name;
  double call_timeout_s = 0;  // 0: not given

  void AddTo(CLI::App& app) {
    app.add_option("--token-file", token_file,
                   "file holding the servers' token (trailing whitespace dropped); default $SAM_TOKEN");
    app.add_flag("--tls", tls, "connect with TLS, trusting the system's root certificates");
    app.add_option("--tls-root-cert", tls_root_cert, "PEM certificate to trust for TLS (implies --tls)");
    app.add_option("--tls-server-name", tls_server_name,
                   "name the servers' certificate carries, when not the host of the address (implies --tls)");
    app.add_option("--call-timeout", call_timeout_s,
                   "seconds a call may take before its server counts as lost (default 20; a robot bridge needs "
                   "more than its reset_timeout_s and action_timeout_s + 10)")
        ->check(cli::FiniteRange(kMinCallTimeout_s, kMaxCallTimeout_s));
  }

  // Reads the token (from --token-file or $SAM_TOKEN).
  ServerConnection Connection() const {
    ServerConnection connection;
    connection.token = ResolveToken(token_file);
    connection.use_tls = tls || !tls_root_cert.empty() || !tls_server_name.empty();
    connection.tls_root_cert_path = tls_root_cert;
    connection.tls_server_name = tls_server_name;
    if (call_timeout_s > 0) connection.call_timeout_s = call_timeout_s;
    return connection;
  }
};

// sam_learner's and sam_eval's: --servers and --envs-per-server, then the connection flags.
struct ServerFlags : ConnectionFlags {
  std::string servers;
  int envs_per_server = 1;

  void AddTo(CLI::App& app) {
    app.add_option("--servers", servers, "comma-separated sam_env_server addresses (host:port)");
    app.add_option("--envs-per-server", envs_per_server, "instances per server")->check(CLI::PositiveNumber);
    ConnectionFlags::AddTo(app);
  }

  std::vector<std::string> ServerList() const {
    return servers.empty() ? std::vector<std::string>{} : client::ParseServerList(servers);
  }
};

}  // namespace sam::learner

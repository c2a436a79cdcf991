#include "learner/vector_env/server_connection.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sam::learner {
namespace {

std::string TrimTrailingWhitespace(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return text;
}

std::string ReadPem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("--tls-root-cert '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN") == std::string::npos) {
    throw std::invalid_argument("--tls-root-cert '" + path + "' holds no PEM certificate");
  }
  return text.str();
}

}  // namespace

client::EnvClientOptions ClientOptionsFor(const std::string& address, const ServerConnection& connection) {
  client::EnvClientOptions options;
  options.address = address;
  options.call_timeout =
      std::chrono::milliseconds(std::llround(1000 * connection.call_timeout_s.value_or(kDefaultCallTimeout_s)));
  options.connect_timeout = std::chrono::milliseconds(10000);
  options.token = connection.token;
  options.use_tls = connection.use_tls;
  options.tls_root_certs_pem = connection.use_tls && !connection.tls_root_cert_path.empty()
                                   ? ReadPem(connection.tls_root_cert_path)
                                   : std::string();
  options.tls_server_name_override = connection.tls_server_name;
  return options;
}

std::string ResolveToken(const std::string& token_file) {
  if (token_file.empty()) {
    const char* variable = std::getenv("SAM_TOKEN");
    return variable ? TrimTrailingWhitespace(variable) : std::string();
  }
  std::ifstream in(token_file, std::ios::binary);
  if (!in) throw std::invalid_argument("--token-file '" + token_file + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string token = TrimTrailingWhitespace(text.str());
  if (token.empty()) throw std::invalid_argument("--token-file '" + token_file + "' holds no token (it is empty)");
  return token;
}

std::vector<std::string> ExpandServerAddresses(const std::vector<std::string>& servers) {
  std::vector<std::string> expanded;
  for (const auto& server : servers) {
    const client::ServerAddress address = client::ParseServerAddress(server);
    if (address.host.front() == '[') {
      expanded.push_back(server);  // an IPv6 literal: nothing to resolve
      continue;
    }
    const std::string& host = address.host;
    const std::string port = std::to_string(address.port);
    addrinfo hints{};
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_family = AF_UNSPEC;
    addrinfo* results = nullptr;
    if (getaddrinfo(host.c_str(), port.c_str(), &hints, &results) != 0 || results == nullptr) {
      throw std::runtime_error("server '" + server + "': cannot resolve host '" + host + "'");
    }
    std::set<std::string> ipv4, ipv6;
    for (addrinfo* a = results; a != nullptr; a = a->ai_next) {
      char text[INET6_ADDRSTRLEN] = {};
      if (a->ai_family == AF_INET) {
        inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ai_addr)->sin_addr, text, sizeof(text));
        ipv4.insert(text);
      } else if (a->ai_family == AF_INET6) {
        inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(a->ai_addr)->sin6_addr, text, sizeof(text));
        ipv6.insert(text);
      }
    }
    freeaddrinfo(results);
    // One server per address; a host with IPv4 addresses is taken by those alone (so "localhost"
    // is one server, not 127.0.0.1 and ::1).
    if (!ipv4.empty()) {
      for (const auto& ip : ipv4) expanded.push_back(ip + ":" + port);
    } else {
      for (const auto& ip : ipv6) expanded.push_back("[" + ip + "]:" + port);
    }
  }
  return expanded;
}

}  // namespace sam::learner

// Starts a real host process (sam_env_server, sam_robot_bridge) on a free loopback port and
// stops it with SIGTERM: for the benchmark and the end-to-end tests.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace sam::service {

class ServerProcess {
 public:
  // Runs `binary --host 127.0.0.1 --port 0 <extra_args>` and waits (up to 60 s) for its
  // "<binary's file name> ready on <address>" line. Throws std::runtime_error with its output otherwise.
  ServerProcess(const std::string& binary, const std::vector<std::string>& extra_args);
  ~ServerProcess();  // Stop() when still running
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }
  // Sends `signal_number` (SIGTERM = 15 by default) and waits up to `timeout_s`; returns the
  // exit status (or 128+signal; -1 if it had to be killed).
  int Stop(double timeout_s = 30.0, int signal_number = 15);

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string address_;
};

// A loopback port free now (bound once, then released for a server to take).
int FreeLoopbackPort();

// The directory of the running executable, to find sibling binaries.
std::string ExecutableDirectory();

}  // namespace sam::service

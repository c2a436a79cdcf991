// A running Environment host: the Environment service over the instances of one factory, plus
// the standard health and reflection services on one listening port, TLS when asked, and a
// housekeeping thread that closes idle instances and logs throughput. sam_env_server hosts
// simulations (simulation_instances.h), sam_robot_bridge tracked robots; tests run it in-process.
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <grpcpp/server.h>

#include "server/service/environment_service.h"

namespace sam::service {

struct EnvServerOptions {
  std::string server_name = "sam_env_server";  // in its log lines
  std::string host = "127.0.0.1";
  int port = 50051;  // 0 = any free port (see EnvServer::port())
  EnvServiceOptions service;
  std::chrono::milliseconds idle_timeout{0};        // 0 = never close idle instances
  std::chrono::milliseconds stats_interval{10000};  // throughput log period; 0 = never
  std::string tls_cert_path;                        // PEM certificate chain; with tls_key_path enables TLS
  std::string tls_key_path;                         // PEM private key
  // gRPC's own limits: threads serving unary calls (past it new calls get RESOURCE_EXHAUSTED;
  // 0 = 2 x max_envs + 16, so every instance can have a call in flight and a few spare) and
  // concurrent calls on one client connection (HTTP/2 MAX_CONCURRENT_STREAMS).
  int max_threads = 0;
  int max_calls_per_connection = 128;
  // After the drain's grace, running steps are abandoned; this long is allowed for that.
  std::chrono::milliseconds abandon_timeout{2000};
};

class EnvServer {
 public:
  // Binds and starts serving the instances `factory` makes. Throws std::runtime_error naming
  // the address when it cannot bind, or a TLS file that cannot be read; sim::ConfigError for a
  // default env the factory does not serve.
  EnvServer(const EnvServerOptions& options, std::shared_ptr<InstanceFactory> factory);
  // A server of simulations (SimulationInstanceFactory).
  explicit EnvServer(const EnvServerOptions& options);
  ~EnvServer();  // Shutdown()
  EnvServer(const EnvServer&) = delete;
  EnvServer& operator=(const EnvServer&) = delete;

  int port() const { return port_; }
  std::string address() const;  // host:port as clients dial it
  EnvironmentService& service() { return *service_; }

  // Stops every instance (HostedInstance::Stop with `cause`: a robot's wheels stop now),
  // refuses new work (UNAVAILABLE), lets the work in flight finish (at most `grace`), abandons
  // what is still running at its next physics step (its clients get UNAVAILABLE), stops the gRPC
  // server (closing idle connections and open streams), then closes every instance. Returns
  // within about grace + abandon_timeout + 0.25 s. Idempotent and thread-safe: a second call
  // returns at once with a default report.
  struct ShutdownReport {
    bool finished_within_grace = true;  // no work was left running when the grace had passed
    bool abandoned_running_work = false;
    bool stopped_after_abandoning = true;  // false: work still ran abandon_timeout after it was abandoned
    int instances_closed = 0;
  };
  ShutdownReport Shutdown(std::chrono::milliseconds grace = std::chrono::milliseconds(5000),
                          const std::string& cause = "shutdown");

 private:
  void Housekeeping();

  EnvServerOptions options_;
  std::unique_ptr<EnvironmentService> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool shut_down_ = false;
  std::thread housekeeping_;
};

}  // namespace sam::service

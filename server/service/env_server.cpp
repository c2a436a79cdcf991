#include "server/service/env_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/resource_quota.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "server/service/simulation_instances.h"
#include "server/tls/openssl_lifetime.h"

namespace sam::service {

namespace {

std::string ReadFile(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(std::string("cannot read ") + what + " file '" + path + "'");
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::shared_ptr<grpc::ServerCredentials> MakeCredentials(const EnvServerOptions& options) {
  const bool has_cert = !options.tls_cert_path.empty();
  const bool has_key = !options.tls_key_path.empty();
  if (has_cert != has_key) {
    throw std::invalid_argument("TLS needs both --tls-cert and --tls-key; got only " +
                                std::string(has_cert ? "--tls-cert '" + options.tls_cert_path + "'"
                                                     : "--tls-key '" + options.tls_key_path + "'"));
  }
  if (!has_cert) return grpc::InsecureServerCredentials();
  sam::tls::InitialiseOpenSslWithoutExitCleanup();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back(
      {ReadFile(options.tls_key_path, "TLS key"), ReadFile(options.tls_cert_path, "TLS certificate")});
  return grpc::SslServerCredentials(ssl);
}

std::string JoinHostPort(const std::string& host, int port) {
  const bool ipv6 = host.find(':') != std::string::npos && host.front() != '[';
  return (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

}  // namespace

EnvServer::EnvServer(const EnvServerOptions& options)
    : EnvServer(options, std::make_shared<SimulationInstanceFactory>()) {}

EnvServer::EnvServer(const EnvServerOptions& options, std::shared_ptr<InstanceFactory> factory) : options_(options) {
  if (options.port < 0 || options.port > 65535) {
    throw std::runtime_error("port must be in [0, 65535] (0 = any free port); got " + std::to_string(options.port));
  }
  if (options.max_threads != 0 && options.max_threads < 4) {
    throw std::runtime_error("max_threads must be 0 (automatic) or >= 4 (gRPC needs a few to poll); got " +
                             std::to_string(options.max_threads));
  }
  const int max_threads = options.max_threads != 0 ? options.max_threads : 2 * options.service.max_envs + 16;
  if (options.max_calls_per_connection < 1) {
    throw std::runtime_error("max_calls_per_connection must be >= 1; got " +
                             std::to_string(options.max_calls_per_connection));
  }
  service_ = std::make_unique<EnvironmentService>(options.service, std::move(factory));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  const std::string listen_address = JoinHostPort(options.host, options.port);
  builder.AddListeningPort(listen_address, MakeCredentials(options), &port_);
  builder.RegisterService(service_.get());
  builder.SetMaxReceiveMessageSize(4 * 1024 * 1024);
  builder.SetMaxSendMessageSize(64 * 1024 * 1024);
  grpc::ResourceQuota quota(options.server_name);
  quota.SetMaxThreads(max_threads);
  builder.SetResourceQuota(quota);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, options.max_calls_per_connection);
  // gRPC sets SO_REUSEPORT by default, which lets a second server bind a port already in use
  // and split the clients between the two; a port in use must be an error instead.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    throw std::runtime_error("cannot listen on " + listen_address + " (in use, or not an address of this machine)");
  }
  server_->GetHealthCheckService()->SetServingStatus(true);
  spdlog::info("{} {} listening on {} ({}), default env {}, {} workers, at most {} instances{}{}", options.server_name,
               ServerVersion(), address(), options.tls_cert_path.empty() ? "plaintext" : "TLS",
               options.service.default_env_name, service_->num_workers(), options.service.max_envs,
               service_->tokens().empty() ? std::string()
                                          : fmt::format(", token required ({} token{})", service_->tokens().size(),
                                                        service_->tokens().size() == 1 ? "" : "s"),
               options.idle_timeout.count() > 0
                   ? fmt::format(", idle timeout {:.1f} s", options.idle_timeout.count() / 1000.0)
                   : std::string());
  housekeeping_ = std::thread([this] { Housekeeping(); });
}

EnvServer::~EnvServer() { Shutdown(); }

std::string EnvServer::address() const { return JoinHostPort(options_.host, port_); }

EnvServer::ShutdownReport EnvServer::Shutdown(std::chrono::milliseconds grace, const std::string& cause) {
  ShutdownReport report;
  {
    std::lock_guard lock(mutex_);
    if (shut_down_) return report;
    shut_down_ = true;
    stopping_ = true;
    wake_.notify_all();
  }
  service_->StopAll(cause);
  if (housekeeping_.joinable()) housekeeping_.join();
  spdlog::info("shutting down ({}): no new work, finishing the steps in flight", cause);
  server_->GetHealthCheckService()->SetServingStatus(false);
  report.finished_within_grace = service_->DrainWork(grace);
  if (!report.finished_within_grace) {
    spdlog::warn("work still running after the {} ms grace period; abandoning it at its next physics step",
                 grace.count());
    service_->AbandonRunningWork();
    report.abandoned_running_work = true;
    report.stopped_after_abandoning = service_->DrainWork(options_.abandon_timeout);
    if (!report.stopped_after_abandoning) {
      spdlog::error("work still running {} ms after it was abandoned", options_.abandon_timeout.count());
    }
  }
  // Everything has finished: a short deadline lets the last responses go out, then idle
  // connections and open streams are closed instead of waiting for their clients.
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(250));
  server_->Wait();
  report.instances_closed = service_->CloseAll(cause);
  spdlog::info("shut down after {} steps; closed {} instances", service_->steps_total(), report.instances_closed);
  return report;
}

void EnvServer::Housekeeping() {
  using Clock = SteadyClock;
  const SteadyNow& clock_now = options_.service.now;
  const auto idle_timeout = options_.idle_timeout;
  // Wake often enough for both duties: a quarter of the idle timeout, the stats period.
  auto tick = std::chrono::milliseconds(1000);
  if (idle_timeout.count() > 0) tick = std::min(tick, idle_timeout / 4);
  if (options_.stats_interval.count() > 0) tick = std::min(tick, options_.stats_interval);
  tick = std::max(tick, std::chrono::milliseconds(10));
  Clock::time_point last_stats = clock_now();
  std::uint64_t last_steps = service_->steps_total();
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, tick);
    if (stopping_) break;
    lock.unlock();
    if (idle_timeout.count() > 0) service_->CloseIdle(idle_timeout);
    const Clock::time_point now = clock_now();
    if (options_.stats_interval.count() > 0 && now - last_stats >= options_.stats_interval) {
      const std::uint64_t steps = service_->steps_total();
      const double seconds = std::chrono::duration<double>(now - last_stats).count();
      spdlog::info("throughput: {:.1f} steps/s over {:.0f} s, {} instances, {} steps total",
                   static_cast<double>(steps - last_steps) / seconds, seconds, service_->instances_in_use(), steps);
      last_stats = now;
      last_steps = steps;
    }
    lock.lock();
  }
}

}  // namespace sam::service

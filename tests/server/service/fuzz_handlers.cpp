// Fuzz target: arbitrary bytes become requests to the Environment handlers. The first byte
// picks the RPC, the rest is parsed as its request message (unparsable bytes give the empty
// request). A one-byte env_id names one of the instances the run created, so the fuzzer reaches
// live instances. Selector 6 sends a sequence of raw StepStream messages (each prefixed by its
// length byte) over a real loopback stream; selector 7 builds a CreateEnv override list from
// (key byte, length byte, value) triples. Every answer must be one of the contract's codes;
// INTERNAL or a crash is a bug.
#include <grpcpp/server_context.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "server/service/env_server.h"
#include "server/sim/config.h"
#include "tests/server/test_server.h"

namespace {

sam::service::EnvServer& Server() {
  static sam::service::EnvServer* server = [] {
    spdlog::set_level(spdlog::level::off);
    sam::service::EnvServerOptions options;
    options.host = "127.0.0.1";
    options.port = 0;
    options.stats_interval = std::chrono::milliseconds(0);
    options.service.default_env_name = "SmallEmpty";
    options.service.max_envs = 3;
    options.service.threads = 1;
    return new sam::service::EnvServer(options);
  }();
  return *server;
}

sam::service::EnvironmentService& Service() { return Server().service(); }

const std::shared_ptr<grpc::Channel>& Channel() {
  static const std::shared_ptr<grpc::Channel> channel =
      grpc::CreateChannel(Server().address(), grpc::InsecureChannelCredentials());
  return channel;
}

std::vector<std::string>& KnownIds() {
  static std::vector<std::string> ids;
  return ids;
}

void ResolveEnvId(std::string* env_id) {
  if (env_id->size() == 1 && !KnownIds().empty()) {
    *env_id = KnownIds()[static_cast<unsigned char>((*env_id)[0]) % KnownIds().size()];
  }
}

void Check(const grpc::Status& status, const char* rpc) {
  switch (status.error_code()) {
    case grpc::StatusCode::OK:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return;
    case grpc::StatusCode::UNAVAILABLE:  // a stream whose connection broke: not the server's doing
      if (std::string(rpc) == "StepStream") return;
      [[fallthrough]];
    default:
      std::fprintf(stderr, "%s answered code %d: %s\n", rpc, static_cast<int>(status.error_code()),
                   status.error_message().c_str());
      std::abort();
  }
}

// Keeps fuzzed configs from building rooms so big that one input takes seconds.
bool TooExpensive(const sam::v1::CreateEnvRequest& request) {
  const auto& config = request.config();
  if (config.has_room_length() && config.room_length() > 3.0) return true;
  if (config.has_room_width() && config.room_width() > 3.0) return true;
  if (config.has_num_cubes() && config.num_cubes() > 50) return true;
  for (const auto& entry : config.overrides()) {
    if (entry.key() == "room_length" || entry.key() == "room_width") return true;
    if (entry.key() == "num_cubes" && entry.value().size() > 1) return true;  // 10 or more
  }
  return false;
}

// Creates the instance unless its config is too expensive; a created one joins KnownIds().
void CreateAndRemember(const sam::v1::CreateEnvRequest& request, const char* rpc) {
  if (TooExpensive(request)) return;
  grpc::ServerContext context;
  sam::v1::CreateEnvResponse response;
  const grpc::Status status = Service().CreateEnv(&context, &request, &response);
  Check(status, rpc);
  if (status.ok()) KnownIds().push_back(response.env_id());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  auto& service = Service();
  const std::uint8_t selector = data[0] % 8;
  const void* body = data + 1;
  const int body_size = static_cast<int>(size - 1);
  grpc::ServerContext context;
  switch (selector) {
    case 0: {
      sam::v1::GetServerInfoRequest request;
      (void)request.ParseFromArray(body, body_size);
      sam::v1::GetServerInfoResponse response;
      Check(service.GetServerInfo(&context, &request, &response), "GetServerInfo");
      break;
    }
    case 1: {
      sam::v1::CreateEnvRequest request;
      if (!request.ParseFromArray(body, body_size)) request.Clear();
      CreateAndRemember(request, "CreateEnv");
      break;
    }
    case 2: {
      sam::v1::ResetRequest request;
      if (!request.ParseFromArray(body, body_size)) request.Clear();
      ResolveEnvId(request.mutable_env_id());
      sam::v1::ResetResponse response;
      Check(service.Reset(&context, &request, &response), "Reset");
      break;
    }
    case 3:
    case 4: {
      sam::v1::StepRequest request;
      if (!request.ParseFromArray(body, body_size)) request.Clear();
      ResolveEnvId(request.mutable_env_id());
      sam::v1::StepResponse response;
      Check(service.Step(&context, &request, &response), "Step");
      break;
    }
    case 5: {
      sam::v1::CloseEnvRequest request;
      if (!request.ParseFromArray(body, body_size)) request.Clear();
      ResolveEnvId(request.mutable_env_id());
      sam::v1::CloseEnvResponse response;
      const grpc::Status status = service.CloseEnv(&context, &request, &response);
      Check(status, "CloseEnv");
      if (status.ok()) std::erase(KnownIds(), request.env_id());
      break;
    }
    case 6: {
      std::vector<std::string> messages;
      for (std::size_t at = 1; at < size;) {
        const std::size_t length = std::min<std::size_t>(data[at], size - at - 1);
        std::string bytes(reinterpret_cast<const char*>(data + at + 1), length);
        sam::v1::StepRequest request;
        if (request.ParseFromString(bytes) && request.env_id().size() == 1) {
          ResolveEnvId(request.mutable_env_id());
          bytes = request.SerializeAsString();
        }
        messages.push_back(std::move(bytes));
        at += 1 + length;
      }
      std::vector<std::string> responses;
      Check(sam::testing::RawStreamMessages(Channel(), "/sam.v1.Environment/StepStream", messages, &responses),
            "StepStream");
      break;
    }
    case 7: {
      sam::v1::CreateEnvRequest request;
      const auto& keys = sam::sim::ConfigKeys();
      for (std::size_t at = 1; at + 1 < size;) {
        const std::uint8_t key_byte = data[at];
        const std::size_t length = std::min<std::size_t>(data[at + 1] % 32, size - at - 2);
        auto* entry = request.mutable_config()->add_overrides();
        // Mostly real keys; now and then the fuzzed bytes themselves as the key.
        entry->set_key(key_byte < 240 ? keys[key_byte % keys.size()]
                                      : std::string(reinterpret_cast<const char*>(data + at + 2), length));
        entry->set_value(std::string(reinterpret_cast<const char*>(data + at + 2), length));
        at += 2 + length;
      }
      CreateAndRemember(request, "CreateEnv overrides");
      break;
    }
  }
  return 0;
}

// What a hostile or careless client can do to a shared server, and may not: hold capacity
// with refused creates, build configs that validate but do not work, leave orphans behind,
// send unparsable stream messages, flood the log with huge values, or hold threads with
// silent streams.
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <dirent.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "sam/v1/environment.grpc.pb.h"
#include "tests/server/captured_log.h"
#include "tests/server/test_server.h"
#include "tests/server/test_time.h"

namespace sam::testing {
namespace {

using client::RpcCode;

std::shared_ptr<grpc::Channel> ChannelTo(const service::EnvServer& server) {
  grpc::ChannelArguments arguments;
  arguments.SetInt("grpc.use_local_subchannel_pool", 1);  // a connection of its own
  return grpc::CreateCustomChannel(server.address(), grpc::InsecureChannelCredentials(), arguments);
}

grpc::Status Create(v1::Environment::Stub& stub, const v1::CreateEnvRequest& request,
                    v1::CreateEnvResponse* response = nullptr,
                    std::chrono::milliseconds deadline = std::chrono::milliseconds(30000)) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + deadline);
  v1::CreateEnvResponse ignored;
  return stub.CreateEnv(&context, request, response != nullptr ? response : &ignored);
}

TEST(EnvServerHostileClients, RefusedCreatesNeverHoldCapacity) {
  auto options = TestServerOptions();
  options.service.max_envs = 4;
  auto server = StartServer(options);
  auto stub = v1::Environment::NewStub(ChannelTo(*server));
  // A subnormal double passes a >= 0 check but cannot be printed and read back by every parser.
  for (int i = 0; i < 30; ++i) {
    v1::CreateEnvRequest typed;
    typed.mutable_config()->set_collision_penalty(1e-310);
    const grpc::Status status = Create(*stub, typed);
    ASSERT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_NE(status.error_message().find("collision_penalty"), std::string::npos) << status.error_message();
    for (const char* key : {"partial_rewards_scale", "shortest_path_channel_scale"}) {
      v1::CreateEnvRequest overridden;
      auto* entry = overridden.mutable_config()->add_overrides();
      entry->set_key(key);
      entry->set_value("1e-310");
      const grpc::Status override_status = Create(*stub, overridden);
      ASSERT_EQ(override_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << key;
    }
  }
  auto client = ClientFor(*server);
  EXPECT_EQ(client->GetServerInfo().envs_in_use, 0);
  for (int i = 0; i < 4; ++i) EXPECT_NO_THROW(client->CreateEnv({}));  // all the capacity is there
}

TEST(EnvServerHostileClients, ValuesThatValidateWorkAndTheRestAreInvalidArgument) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  auto create = [&](std::vector<std::pair<std::string, std::string>> overrides) {
    return CodeOf([&] { client->CloseEnv(client->CreateEnv({"SmallEmpty", overrides, 1}).env_id); });
  };
  EXPECT_EQ(create({{"num_cubes", "1000"}}), RpcCode::kInvalidArgument);
  try {
    client->CreateEnv({"SmallEmpty", {{"num_cubes", "1000"}}, 1});
  } catch (const client::EnvClientError& error) {
    EXPECT_NE(error.server_message().find("[1, " + std::to_string(sim::MaxCubesForRoom(1.0, 0.5)) + "]"),
              std::string::npos)
        << "the message states the room's bound: " << error.server_message();
  }
  EXPECT_EQ(create({{"shortest_path_channel_scale", "1e308"}}), RpcCode::kInvalidArgument);
  EXPECT_EQ(create({{"partial_rewards_scale", "1e300"}}), RpcCode::kInvalidArgument);
  EXPECT_EQ(create({{"random_seed", "18446744073709551616"}}), RpcCode::kInvalidArgument);  // 2^64
  EXPECT_EQ(create({{"random_seed", "18446744073709551615"}}), RpcCode::kOk);               // 2^64 - 1
  EXPECT_EQ(create({{"inactivity_cutoff", "2147483648"}}), RpcCode::kInvalidArgument);      // 2^31

  // The largest values allowed build, reset and step, with finite observations and rewards.
  const std::string max_cubes = std::to_string(sim::MaxCubesForRoom(1.0, 0.5));
  client::RemoteEnvironment crowded(client, {"SmallEmpty",
                                             {{"num_cubes", max_cubes},
                                              {"shortest_path_channel_scale", "100"},
                                              {"distance_to_receptacle_channel_scale", "100"},
                                              {"use_distance_to_receptacle_channel", "true"},
                                              {"partial_rewards_scale", "100"},
                                              {"collision_penalty", "100"}},
                                             3});
  const sim::Observation& first = crowded.Reset(3);
  for (float value : first.data) ASSERT_TRUE(std::isfinite(value));
  for (int action : {0, 4000, 9215}) {
    const sim::StepResult result = crowded.Step(action);
    ASSERT_TRUE(std::isfinite(result.info.reward));
    for (float value : result.observation.data) ASSERT_TRUE(std::isfinite(value));
  }
}

TEST(EnvServerHostileClients, ACreateWhoseClientGaveUpIsAbandoned) {
  auto options = TestServerOptions();
  options.service.threads = 1;  // every create queues behind the one before
  auto server = StartServer(options);
  auto stub = v1::Environment::NewStub(ChannelTo(*server));
  // Two slow creates (the largest room, a few hundred ms each) keep the one worker busy...
  v1::CreateEnvRequest slow;
  slow.mutable_config()->set_env_name("LargeColumns");
  slow.mutable_config()->set_room_length(sim::kMaxRoomSide_m);
  slow.mutable_config()->set_room_width(sim::kMaxRoomSide_m);
  std::vector<std::thread> slow_clients;
  for (int i = 0; i < 2; ++i) slow_clients.emplace_back([&] { EXPECT_TRUE(Create(*stub, slow).ok()); });
  EXPECT_TRUE(PollUntil([&] { return server->service().work_running() == 2; }));
  // ...while the next one, queued behind them, gives up long before its turn.
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = Create(*stub, v1::CreateEnvRequest(), nullptr, std::chrono::milliseconds(100));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  for (auto& thread : slow_clients) thread.join();
  const double slow_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The abandoned create's turn comes after the slow ones; its handler then returns.
  EXPECT_TRUE(PollUntil([&] { return server->service().work_running() == 0; }));
  EXPECT_EQ(server->service().instances_in_use(), 2)
      << "only the creates whose clients waited are kept (the slow ones took " << slow_s << " s)";
}

TEST(EnvServerHostileClients, AStreamMessageThatDoesNotParseIsInvalidArgument) {
  auto server = StartServer();
  auto client = ClientFor(*server);
  client::RemoteEnvironment env(client, {"SmallEmpty", {}, 2});
  env.Reset(2);
  v1::StepRequest valid;
  valid.set_env_id(env.env_id());
  valid.set_action(4000);
  const std::string garbage("\x0a\x05\xc3\x28\xa0\xa1\xe2", 7);  // env_id that is not UTF-8
  std::vector<std::string> responses;
  const grpc::Status status =
      RawStreamMessages(ChannelTo(*server), "/sam.v1.Environment/StepStream",
                        {valid.SerializeAsString(), garbage, valid.SerializeAsString()}, &responses);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_NE(status.error_message().find("message 2"), std::string::npos) << status.error_message();
  EXPECT_EQ(responses.size(), 1u);  // the first step was answered, nothing after the bad message
  EXPECT_EQ(env.Step(4000).info.steps, 2);
}

TEST(EnvServerHostileClients, HugeValuesComeBackAsShortMessagesAndFloodsAreRateLimited) {
  CapturedLog log;
  auto server = StartServer();
  auto client = ClientFor(*server);
  const std::string huge(20000, 'x');
  try {
    client->CreateEnv({huge, {}, std::nullopt});
    FAIL() << "an env_name of 20 kB was accepted";
  } catch (const client::EnvClientError& error) {
    EXPECT_EQ(error.code(), RpcCode::kInvalidArgument) << "not RESOURCE_EXHAUSTED from the transport";
    EXPECT_LT(error.server_message().size(), 1200u);
    EXPECT_NE(error.server_message().find("20000 bytes"), std::string::npos) << error.server_message();
  }
  for (const auto& [rpc, call] : std::vector<std::pair<std::string, std::function<void()>>>{
           {"Step", [&] { client->Step(huge, 0); }},
           {"Reset", [&] { client->Reset(huge); }},
           {"CloseEnv", [&] { client->CloseEnv(huge); }},
           {"CreateEnv",
            [&] {
              client->CreateEnv({"", {{huge, "1"}}, std::nullopt});
            }},
           {"CreateEnv", [&] {
              client->CreateEnv({"", {{"num_cubes", huge}}, std::nullopt});
            }}}) {
    try {
      call();
      FAIL() << rpc;
    } catch (const client::EnvClientError& error) {
      EXPECT_TRUE(error.code() == RpcCode::kNotFound || error.code() == RpcCode::kInvalidArgument) << error.what();
      EXPECT_LT(error.server_message().size(), 1200u) << rpc;
    }
  }
  for (int i = 0; i < 300; ++i) EXPECT_EQ(CodeOf([&] { client->Step(huge, 0); }), RpcCode::kNotFound);
  std::size_t bytes = 0;
  int step_failures = 0;
  for (const std::string& line : log.lines()) {
    bytes += line.size();
    step_failures += line.find("Step from") != std::string::npos;
  }
  EXPECT_LT(bytes, 64u * 1024) << "306 failing calls with 20 kB values";
  EXPECT_LE(step_failures, 10) << "identical failures are rate-limited";
  EXPECT_GE(step_failures, 1);
}

int ThreadsOfThisProcess() {
  int count = 0;
  if (DIR* tasks = opendir("/proc/self/task")) {
    while (dirent* entry = readdir(tasks)) count += entry->d_name[0] != '.';
    closedir(tasks);
  }
  return count;
}

// Opens `count` StepStreams that send nothing, spread over `connections` connections.
class SilentStreams {
 public:
  SilentStreams(const service::EnvServer& server, int count, int connections) {
    for (int c = 0; c < connections; ++c) stubs_.push_back(std::make_unique<grpc::GenericStub>(ChannelTo(server)));
    for (int i = 0; i < count; ++i) {
      auto& call = calls_.emplace_back(std::make_unique<Call>());
      call->stream =
          stubs_[static_cast<std::size_t>(i % connections)]->PrepareCall(&call->context,
                                                                         "/sam.v1.Environment/StepStream", &queue_);
      call->stream->StartCall(call.get());
    }
    for (int i = 0; i < count; ++i) {
      void* tag = nullptr;
      bool ok = false;
      queue_.Next(&tag, &ok);
    }
  }
  ~SilentStreams() {
    for (auto& call : calls_) {
      call->context.TryCancel();
      call->stream->Finish(&call->status, &call->status);
    }
    for (std::size_t i = 0; i < calls_.size(); ++i) {
      void* tag = nullptr;
      bool ok = false;
      queue_.Next(&tag, &ok);
    }
    queue_.Shutdown();
    void* tag = nullptr;
    bool ok = false;
    while (queue_.Next(&tag, &ok)) {
    }
  }

 private:
  struct Call {
    grpc::ClientContext context;
    std::unique_ptr<grpc::GenericClientAsyncReaderWriter> stream;
    grpc::Status status;
  };
  std::vector<std::unique_ptr<grpc::GenericStub>> stubs_;
  grpc::CompletionQueue queue_;
  std::vector<std::unique_ptr<Call>> calls_;
};

TEST(EnvServerHostileClients, SilentStreamsHoldNoThreadsAndAreCapped) {
  auto options = TestServerOptions();
  options.service.max_streams = 400;
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  client->GetServerInfo();
  const int threads_before = ThreadsOfThisProcess();
  {
    SilentStreams streams(*server, 300, 3);
    PollUntil([&] { return server->service().streams_open() >= 300; });
    EXPECT_EQ(server->service().streams_open(), 300);
    EXPECT_LT(ThreadsOfThisProcess() - threads_before, 40) << "300 silent streams";
    // The server still serves everyone else.
    client::RemoteEnvironment env(client, {"SmallEmpty", {}, 1});
    env.Reset(1);
    EXPECT_EQ(env.Step(4000).info.steps, 1);
  }
  PollUntil([&] { return server->service().streams_open() == 0; });
  EXPECT_EQ(server->service().streams_open(), 0) << "closed streams give their slots back";
}

TEST(EnvServerHostileClients, UnaryCallsPastTheThreadQuotaAreResourceExhausted) {
  auto options = TestServerOptions();
  options.max_threads = 4;
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  // Slow steps (the largest room) keep the threads that serve them busy.
  client::RemoteEnvironment slow(client, {"LargeColumns", {{"room_length", "10"}, {"room_width", "10"}}, 1});
  slow.Reset(1);
  const int threads_before = ThreadsOfThisProcess();
  std::atomic<int> exhausted{0};
  std::atomic<int> served{0};
  std::vector<std::thread> callers;
  for (int k = 0; k < 10; ++k) {
    callers.emplace_back([&, k] {
      const RpcCode code = CodeOf([&] { client->Step(slow.env_id(), 100 * k); });
      if (code == RpcCode::kResourceExhausted) ++exhausted;
      if (code == RpcCode::kOk || code == RpcCode::kFailedPrecondition) ++served;
    });
  }
  for (auto& thread : callers) thread.join();
  EXPECT_GE(exhausted, 1) << "10 concurrent calls on a server with --max-threads 4";
  EXPECT_GE(served, 1);
  EXPECT_EQ(exhausted + served, 10);
  EXPECT_LT(ThreadsOfThisProcess() - threads_before, 10);
  EXPECT_EQ(CodeOf([&] { client->GetServerInfo(); }), RpcCode::kOk);  // still serving
}

TEST(EnvServerHostileClients, StreamsPastTheCapAreResourceExhausted) {
  auto options = TestServerOptions();
  options.service.max_streams = 3;
  auto server = StartServer(options);
  auto client = ClientFor(*server);
  client::RemoteEnvironment env(client, {"SmallEmpty", {}, 1});
  env.Reset(1);
  {
    SilentStreams streams(*server, 3, 1);
    EXPECT_TRUE(PollUntil([&] { return server->service().streams_open() >= 3; }));
    auto fourth = client->OpenStepStream(env.env_id());
    try {
      fourth->Step(4000);
      FAIL() << "a fourth stream was served with --max-streams 3";
    } catch (const client::EnvClientError& error) {
      EXPECT_EQ(error.code(), RpcCode::kResourceExhausted);
      EXPECT_NE(error.server_message().find("--max-streams 3"), std::string::npos) << error.server_message();
    }
    EXPECT_EQ(env.Step(4000).info.steps, 1);  // unary calls still work
  }
  EXPECT_TRUE(PollUntil([&] { return server->service().streams_open() == 0; }));
  auto again = client->OpenStepStream(env.env_id());
  EXPECT_EQ(again->Step(4000).info.steps, 2);
}

}  // namespace
}  // namespace sam::testing

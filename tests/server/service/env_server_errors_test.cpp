// Every status code of the contract, with a message naming the value, and the server still
// serving (other instances undisturbed) afterwards.
#include <gtest/gtest.h>

#include "sam/v1/environment.grpc.pb.h"
#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

using client::RpcCode;

// The EnvClientError `call` throws; fails the test when it throws nothing.
template <typename Call>
client::EnvClientError ErrorOf(Call&& call) {
  try {
    call();
  } catch (const client::EnvClientError& error) {
    return error;
  }
  ADD_FAILURE() << "the call succeeded";
  return client::EnvClientError(RpcCode::kOk, "", "", "");
}

class EnvServerErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = StartServer();
    client_ = ClientFor(*server_);
    bystander_ = std::make_unique<client::RemoteEnvironment>(client_, client::EnvRequest{"SmallEmpty", {}, 1});
    bystander_->Reset(1);
    bystander_->Step(1000);
  }
  // The bystander instance keeps stepping from where it was, and new instances still work.
  void ExpectStillServing() {
    EXPECT_EQ(bystander_->Step(2000).info.steps, 2);
    client::RemoteEnvironment fresh(client_, {"SmallEmpty", {}, 2});
    fresh.Reset(2);
    EXPECT_EQ(fresh.Step(3000).info.steps, 1);
  }
  std::unique_ptr<service::EnvServer> server_;
  std::shared_ptr<client::EnvClient> client_;
  std::unique_ptr<client::RemoteEnvironment> bystander_;
};

TEST_F(EnvServerErrors, UnknownEnvIdIsNotFound) {
  for (const auto& error :
       {ErrorOf([&] { client_->Step("env-nope", 0); }), ErrorOf([&] { client_->Reset("env-nope"); }),
        ErrorOf([&] { client_->CloseEnv("env-nope"); })}) {
    EXPECT_EQ(error.code(), RpcCode::kNotFound);
    EXPECT_NE(error.server_message().find("env-nope"), std::string::npos) << error.what();
  }
  ExpectStillServing();
}

TEST_F(EnvServerErrors, EmptyEnvIdIsInvalidArgument) {
  EXPECT_EQ(CodeOf([&] { client_->Step("", 0); }), RpcCode::kInvalidArgument);
  ExpectStillServing();
}

TEST_F(EnvServerErrors, ActionOutOfRangeIsInvalidArgumentAndChangesNothing) {
  for (int action : {-1, 96 * 96, 1 << 30}) {
    const auto error = ErrorOf([&] { bystander_->Step(action); });
    EXPECT_EQ(error.code(), RpcCode::kInvalidArgument);
    EXPECT_NE(error.server_message().find(std::to_string(action)), std::string::npos) << error.what();
    EXPECT_NE(error.server_message().find("9216"), std::string::npos) << error.what();
  }
  // An int64 beyond int range must not wrap into a valid action.
  v1::StepRequest request;
  request.set_env_id(bystander_->env_id());
  request.set_action((std::int64_t{1} << 32) + 5);
  auto stub = v1::Environment::NewStub(grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  v1::StepResponse response;
  EXPECT_EQ(stub->Step(&context, request, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ExpectStillServing();
}

TEST_F(EnvServerErrors, UnknownEnvNameAndBadConfigAreInvalidArgument) {
  const auto unknown_name = ErrorOf([&] { client_->CreateEnv({"HugeMaze", {}, std::nullopt}); });
  EXPECT_EQ(unknown_name.code(), RpcCode::kInvalidArgument);
  EXPECT_NE(unknown_name.server_message().find("HugeMaze"), std::string::npos);
  EXPECT_NE(unknown_name.server_message().find("LargeDivider"), std::string::npos);

  const auto bad_value = ErrorOf([&] { client_->CreateEnv({"", {{"num_cubes", "many"}}, std::nullopt}); });
  EXPECT_EQ(bad_value.code(), RpcCode::kInvalidArgument);
  EXPECT_NE(bad_value.server_message().find("many"), std::string::npos);

  const auto bad_key = ErrorOf([&] { client_->CreateEnv({"", {{"gravity", "0"}}, std::nullopt}); });
  EXPECT_EQ(bad_key.code(), RpcCode::kInvalidArgument);
  EXPECT_NE(bad_key.server_message().find("gravity"), std::string::npos);

  const auto impossible = ErrorOf([&] { client_->CreateEnv({"", {{"num_cubes", "0"}}, std::nullopt}); });
  EXPECT_EQ(impossible.code(), RpcCode::kInvalidArgument);
  EXPECT_NE(impossible.server_message().find("num_cubes"), std::string::npos);

  // A typed field goes through the same validation.
  v1::CreateEnvRequest request;
  request.mutable_config()->set_ministep_size(-1.0);
  auto stub = v1::Environment::NewStub(grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  v1::CreateEnvResponse response;
  const grpc::Status status = stub->CreateEnv(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("ministep_size"), std::string::npos) << status.error_message();
  EXPECT_EQ(client_->GetServerInfo().envs_in_use, 1);  // failed creations hold no capacity
  ExpectStillServing();
}

TEST_F(EnvServerErrors, StepBeforeResetOrAfterDoneIsFailedPrecondition) {
  const client::CreatedEnv created = client_->CreateEnv({"", {{"inactivity_cutoff", "1"}}, 4});
  EXPECT_EQ(ErrorOf([&] { client_->Step(created.env_id, 0); }).code(), RpcCode::kFailedPrecondition);
  client_->Reset(created.env_id, 4);
  sim::StepResult last;
  for (int i = 0; i < 20 && !last.info.done; ++i) last = client_->Step(created.env_id, 0);
  ASSERT_TRUE(last.info.done);
  EXPECT_EQ(last.observation.data.size(), 4u * 96 * 96);  // the final observation still comes back
  EXPECT_EQ(ErrorOf([&] { client_->Step(created.env_id, 0); }).code(), RpcCode::kFailedPrecondition);
  client_->Reset(created.env_id);
  EXPECT_EQ(client_->Step(created.env_id, 0).info.steps, 1);
  ExpectStillServing();
}

TEST_F(EnvServerErrors, GarbageBytesOnTheWireAreRejectedWithoutHarm) {
  auto channel = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
  const std::string garbage[] = {std::string("\xff\xff\xff\xff", 4), std::string("\x0a\x05\xc3\x28\xa0\xa1\xe2", 7),
                                 std::string(300, '\x80')};
  for (const char* method : {"/sam.v1.Environment/Step", "/sam.v1.Environment/CreateEnv", "/sam.v1.Environment/Reset",
                             "/sam.v1.Environment/CloseEnv"}) {
    for (const std::string& bytes : garbage) {
      std::string response;
      EXPECT_FALSE(RawUnaryCall(channel, method, bytes, &response).ok()) << method;
    }
  }
  ExpectStillServing();
}

TEST_F(EnvServerErrors, StreamErrorsEndTheStreamWithTheirCode) {
  client::RemoteEnvironment streamed(client_, {"SmallEmpty", {}, 6});
  streamed.Reset(6);
  auto stream = client_->OpenStepStream(streamed.env_id());
  EXPECT_EQ(stream->Step(500).info.steps, 1);
  EXPECT_EQ(CodeOf([&] { stream->Step(-3); }), RpcCode::kInvalidArgument);
  EXPECT_EQ(streamed.Step(600).info.steps, 2);  // the rejected action changed nothing

  auto unknown = client_->OpenStepStream("env-missing");
  EXPECT_EQ(CodeOf([&] { unknown->Step(0); }), RpcCode::kNotFound);
  ExpectStillServing();
}

}  // namespace
}  // namespace sam::testing

// The standard grpc.health.v1.Health service and server reflection answer, so stock gRPC
// tools (grpc_health_probe, grpcurl) work; they stay open when a token is required.
#include <gtest/gtest.h>

#include "tests/server/test_server.h"

namespace sam::testing {
namespace {

std::shared_ptr<grpc::Channel> ChannelTo(const service::EnvServer& server) {
  return grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
}

TEST(EnvServerStandardServices, HealthCheckSaysServing) {
  auto options = TestServerOptions();
  options.service.token = "probe-needs-no-token";
  auto server = StartServer(options);
  std::string response;
  // HealthCheckRequest{service: ""} is the empty message.
  const grpc::Status status = RawUnaryCall(ChannelTo(*server), "/grpc.health.v1.Health/Check", "", &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  // HealthCheckResponse{status: SERVING (1)}: field 1, varint 1.
  EXPECT_EQ(response, std::string("\x08\x01", 2));
}

TEST(EnvServerStandardServices, ReflectionListsTheEnvironmentService) {
  auto server = StartServer();
  std::string response;
  // ServerReflectionRequest{list_services: ""}: field 7, length-delimited, empty.
  const grpc::Status status =
      RawStreamOneMessage(ChannelTo(*server), "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                          std::string("\x3a\x00", 2), &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_NE(response.find("sam.v1.Environment"), std::string::npos);
  EXPECT_NE(response.find("grpc.health.v1.Health"), std::string::npos);
}

}  // namespace
}  // namespace sam::testing

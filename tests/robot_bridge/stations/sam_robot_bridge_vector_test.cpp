// sam_robot_bridge as a real process with a real station whose Vector is the fake gateway on
// loopback: the gateway answers its first authenticated call only after 3 s, as a robot that has
// just booted does (it refreshes its tokens first), and the bridge still starts, holds control,
// and releases it when it is stopped.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <fstream>
#include <sstream>

#include "server/harness/server_process.h"
#include "tests/robot_bridge/robots/fake_vector_server.h"
#include "tests/robot_bridge/stations/vector_station_folder.h"

namespace sam::testing {
namespace {

using bridge::testing::FakeVectorServer;

constexpr char kName[] = "Vector-B00T";
constexpr char kGuid[] = "Zmlyc3QtY2FsbC10ZXN0";

std::string ExampleTags() {
  std::ostringstream text;
  text << std::ifstream(SAM_BRIDGE_EXAMPLES "/tags.yaml").rdbuf();
  return text.str();
}

TEST(RobotBridgeProcess, StartsAgainstAVectorWhoseFirstCallAfterABootTakesThreeSeconds) {
  const bridge::testing::CertificateAndKey tls = bridge::testing::MakeSelfSignedCertificate(kName);
  FakeVectorServer gateway(tls, kGuid, {.first_call_delay_s = 3.0});
  // One black camera frame: the bridge starts without looking at it.
  const VectorStationFolder station("sam_bridge_vector_test",
                                    {.robot_name = kName,
                                     .guid = kGuid,
                                     .cert_pem = tls.cert_pem,
                                     .gateway_port = gateway.port(),
                                     .intrinsics = bridge::CameraIntrinsics::Pinhole(600.0, {640, 480}),
                                     .tags_yaml = ExampleTags(),
                                     .frames = {cv::Mat::zeros(480, 640, CV_8UC3)}});
  {
    service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--config", station.config().string()});
    const FakeVectorServer::Record record = gateway.record();
    ASSERT_EQ(record.control_requests.size(), 1u);
    EXPECT_TRUE(record.control_stream_open);
    EXPECT_EQ(record.unauthenticated_calls, 0);
    EXPECT_EQ(bridge.Stop(), 0);
  }
  ASSERT_TRUE(gateway.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
  EXPECT_EQ(gateway.record().control_releases, 1);
}

}  // namespace
}  // namespace sam::testing

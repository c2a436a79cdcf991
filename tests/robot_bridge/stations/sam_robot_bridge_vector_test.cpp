// sam_robot_bridge as a real process with a real station whose Vector is the fake gateway on
// loopback: the gateway answers its first authenticated call only after 3 s, as a robot that has
// just booted does (it refreshes its tokens first), and the bridge still starts, holds control,
// and releases it when it is stopped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "server/harness/server_process.h"
#include "tests/robot_bridge/robots/fake_vector_server.h"

namespace sam::testing {
namespace {

using bridge::testing::FakeVectorServer;

constexpr char kName[] = "Vector-B00T";
constexpr char kGuid[] = "Zmlyc3QtY2FsbC10ZXN0";

void WriteFile(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

// A station folder: the robot's certificate and sdk_config.ini entry, a camera calibration, one
// camera frame and the bridge config naming them.
std::filesystem::path WriteStation(const std::string& cert_pem, int gateway_port) {
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path dir =
      std::filesystem::path(tmp ? tmp : "/tmp") / ("sam_bridge_vector_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "frames");
  WriteFile(dir / "Vector-B00T-00e2b007.cert", cert_pem);
  WriteFile(dir / "sdk_config.ini",
            std::string("[00e2b007]\ncert = Vector-B00T-00e2b007.cert\nip = 127.0.0.1\nname = ") + kName +
                "\nguid = " + kGuid + "\n");
  cv::FileStorage calibration((dir / "camera.yaml").string(), cv::FileStorage::WRITE);
  calibration << "image_width" << 640 << "image_height" << 480;
  calibration << "camera_matrix" << (cv::Mat_<double>(3, 3) << 600, 0, 320, 0, 600, 240, 0, 0, 1);
  calibration << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  calibration.release();
  cv::imwrite((dir / "frames" / "frame_0000.png").string(), cv::Mat::zeros(480, 640, CV_8UC3));
  WriteFile(dir / "bridge.yaml",
            "stations:\n"
            "  - name: table-1\n"
            "    room: SmallEmpty\n"
            "    camera: {source: frames, calibration: camera.yaml, frames_per_s: 30}\n"
            "    tags: " SAM_BRIDGE_EXAMPLES
            "/tags.yaml\n"
            "    robot: {driver: vector, name: " +
                std::string(kName) + ", sdk_config: sdk_config.ini, port: " + std::to_string(gateway_port) + "}\n");
  return dir;
}

TEST(RobotBridgeProcess, StartsAgainstAVectorWhoseFirstCallAfterABootTakesThreeSeconds) {
  const bridge::testing::CertificateAndKey tls = bridge::testing::MakeSelfSignedCertificate(kName);
  FakeVectorServer gateway(tls, kGuid, {.first_call_delay_s = 3.0});
  const std::filesystem::path dir = WriteStation(tls.cert_pem, gateway.port());
  {
    service::ServerProcess bridge(SAM_ROBOT_BRIDGE_BINARY, {"--config", (dir / "bridge.yaml").string()});
    const FakeVectorServer::Record record = gateway.record();
    ASSERT_EQ(record.control_requests.size(), 1u);
    EXPECT_TRUE(record.control_stream_open);
    EXPECT_EQ(record.unauthenticated_calls, 0);
    EXPECT_EQ(bridge.Stop(), 0);
  }
  ASSERT_TRUE(gateway.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
  EXPECT_EQ(gateway.record().control_releases, 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sam::testing

#include "robot_bridge/robots/vector_driver.h"

#include <chrono>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "tests/robot_bridge/robots/fake_vector_server.h"
#include "tests/robot_bridge/robots/unauthorized_gateway.h"

namespace sam::bridge {
namespace {

using testing::CertificateAndKey;
using testing::FakeVectorServer;
using testing::MakeSelfSignedCertificate;
using testing::UnauthorizedGateway;
namespace vector_api = Anki::Vector::external_interface;

constexpr char kName[] = "Vector-T3ST";
constexpr char kGuid[] = "Zm9vYmFyMTIzNDU2Nzg5MA==";

const RobotLimits kLimits{.max_wheel_speed_m_per_s = 0.15,
                          .max_turn_rate_rad_per_s = 2.0,
                          .max_wheel_acceleration_m_per_s2 = 0.5,
                          .track_width_m = 0.048};

VectorEndpoint EndpointFor(const FakeVectorServer& server, const std::string& cert_pem, std::string guid = kGuid,
                           std::string name = kName) {
  return {std::move(name), server.address(), cert_pem, "the test certificate", std::move(guid)};
}

VectorDriverOptions FastOptions() {
  return {.connect_timeout_s = 2.0, .control_grant_timeout_s = 2.0, .call_timeout_s = 1.0};
}

// Polls `holds` (the driver hears the robot on its own thread) for up to 5 s.
bool Eventually(const std::function<bool()>& holds) {
  for (int i = 0; i < 1000; ++i) {
    if (holds()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return holds();
}

std::string ConnectError(const VectorEndpoint& endpoint, const VectorDriverOptions& options) {
  try {
    VectorDriver driver(endpoint, kLimits, options);
  } catch (const RobotError& error) {
    return error.what();
  }
  return "connected";
}

class VectorDriverTest : public ::testing::Test {
 protected:
  const CertificateAndKey tls_ = MakeSelfSignedCertificate(kName);
};

TEST_F(VectorDriverTest, HoldsControlAndSendsWheelSpeedsInMillimetresWithTheToken) {
  FakeVectorServer server(tls_, kGuid);
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions());
  FakeVectorServer::Record record = server.record();
  ASSERT_EQ(record.control_requests.size(), 1u);
  EXPECT_EQ(record.control_requests[0], vector_api::ControlRequest::DEFAULT);
  EXPECT_TRUE(record.control_stream_open);
  EXPECT_FALSE(driver.Fault().has_value());

  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, -0.05));
  EXPECT_TRUE(driver.SetWheelSpeeds(0.5, -0.4));  // beyond the 0.15 m/s limit
  record = server.record();
  ASSERT_EQ(record.drives.size(), 2u);
  EXPECT_FLOAT_EQ(record.drives[0].left_wheel_mmps(), 100.0f);
  EXPECT_FLOAT_EQ(record.drives[0].right_wheel_mmps(), -50.0f);
  EXPECT_FLOAT_EQ(record.drives[0].left_wheel_mmps2(), 500.0f);
  EXPECT_FLOAT_EQ(record.drives[0].right_wheel_mmps2(), 500.0f);
  EXPECT_FLOAT_EQ(record.drives[1].left_wheel_mmps(), 150.0f);
  EXPECT_FLOAT_EQ(record.drives[1].right_wheel_mmps(), -150.0f);
  EXPECT_EQ(record.unauthenticated_calls, 0);
}

TEST_F(VectorDriverTest, ABareSelfSignedCertificateWithTheNameAsCommonNameIsPinnedToo) {
  const CertificateAndKey bare = MakeSelfSignedCertificate(kName, /*name_in_common_name_only=*/true);
  FakeVectorServer server(bare, kGuid);
  VectorDriver driver(EndpointFor(server, bare.cert_pem), kLimits, FastOptions());
  EXPECT_TRUE(driver.SetWheelSpeeds(0.02, 0.02));
  EXPECT_EQ(server.record().drives.size(), 1u);
}

TEST_F(VectorDriverTest, StopZeroesTheWheelsAndClosingReleasesControl) {
  FakeVectorServer server(tls_, kGuid);
  {
    VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions());
    driver.SetWheelSpeeds(0.1, 0.1);
    driver.Stop("test stop");
    FakeVectorServer::Record record = server.record();
    ASSERT_EQ(record.drives.size(), 2u);
    EXPECT_FLOAT_EQ(record.drives[1].left_wheel_mmps(), 0.0f);
    EXPECT_FLOAT_EQ(record.drives[1].right_wheel_mmps(), 0.0f);
    EXPECT_EQ(record.stop_all_motors, 1);
    EXPECT_FALSE(driver.SetWheelSpeeds(0.1, 0.1));  // latched
    EXPECT_EQ(server.record().drives.size(), 2u);
    driver.Resume();
    EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  }
  EXPECT_TRUE(server.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
  const FakeVectorServer::Record record = server.record();
  EXPECT_EQ(record.control_releases, 1);
  EXPECT_EQ(record.stop_all_motors, 2);  // the stop on closing
  EXPECT_FLOAT_EQ(record.drives.back().left_wheel_mmps(), 0.0f);
  EXPECT_FLOAT_EQ(record.drives.back().right_wheel_mmps(), 0.0f);
}

TEST_F(VectorDriverTest, AWrongGuidIsRefusedWithAClearError) {
  FakeVectorServer server(tls_, kGuid);
  const std::string error = ConnectError(EndpointFor(server, tls_.cert_pem, "not-the-guid"), FastOptions());
  EXPECT_NE(error.find("refused the guid"), std::string::npos) << error;
  EXPECT_NE(error.find(kName), std::string::npos) << error;
  EXPECT_GE(server.record().unauthenticated_calls, 1);
  EXPECT_TRUE(server.record().control_requests.empty());
}

TEST_F(VectorDriverTest, AWrongGuidAnsweredWithHttp401BeforeGrpcIsRefusedWithAClearError) {
  UnauthorizedGateway gateway(tls_);
  const VectorEndpoint endpoint{kName, gateway.address(), tls_.cert_pem, "the test certificate", "not-the-guid"};
  const std::string error = ConnectError(endpoint, FastOptions());
  EXPECT_NE(error.find("refused the guid"), std::string::npos) << error;
  EXPECT_NE(error.find("gRPC status 16"), std::string::npos) << error;  // UNAUTHENTICATED, from the HTTP status
  EXPECT_NE(error.find("anki_vector.configure"), std::string::npos) << error;
  EXPECT_EQ(gateway.requests_answered(), 1);
}

TEST_F(VectorDriverTest, ADriverPinnedToAnotherCertificateDoesNotConnect) {
  FakeVectorServer server(tls_, kGuid);
  const CertificateAndKey other = MakeSelfSignedCertificate(kName);  // same name, another key
  VectorDriverOptions options = FastOptions();
  options.connect_timeout_s = 1.0;
  const std::string error = ConnectError(EndpointFor(server, other.cert_pem), options);
  EXPECT_NE(error.find("no TLS connection to Vector 'Vector-T3ST' at " + server.address()), std::string::npos) << error;
  EXPECT_EQ(server.record().unauthenticated_calls, 0);
  EXPECT_TRUE(server.record().control_requests.empty());
}

TEST_F(VectorDriverTest, TheTargetNameMustBeTheNameInTheCertificate) {
  FakeVectorServer server(tls_, kGuid);
  VectorDriverOptions options = FastOptions();
  options.connect_timeout_s = 1.0;
  const std::string error = ConnectError(EndpointFor(server, tls_.cert_pem, kGuid, "Vector-0THR"), options);
  EXPECT_NE(error.find("no TLS connection"), std::string::npos) << error;
  EXPECT_TRUE(server.record().control_requests.empty());
}

TEST_F(VectorDriverTest, ControlNotGrantedInTimeIsAnError) {
  FakeVectorServer server(tls_, kGuid, {.grants_control = false});
  VectorDriverOptions options = FastOptions();
  options.control_grant_timeout_s = 0.3;
  const auto start = std::chrono::steady_clock::now();
  const std::string error = ConnectError(EndpointFor(server, tls_.cert_pem), options);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  EXPECT_NE(error.find("did not grant behavior control within 0.3"), std::string::npos) << error;
  EXPECT_EQ(server.record().control_requests.size(), 1u);
  EXPECT_TRUE(server.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
}

TEST_F(VectorDriverTest, LosingControlIsReportedAndRefusesToDrive) {
  FakeVectorServer server(tls_, kGuid);
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions());
  server.LoseControl();
  ASSERT_TRUE(Eventually([&] { return driver.Fault().has_value(); }));
  EXPECT_NE(driver.Fault()->find("took behavior control back"), std::string::npos) << *driver.Fault();
  try {
    driver.SetWheelSpeeds(0.1, 0.1);
    ADD_FAILURE() << "drove without control";
  } catch (const RobotError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot be driven"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(server.record().drives.empty());
}

// --- The robot as it really behaves -------------------------------------------------------

TEST_F(VectorDriverTest, TheFirstCallAfterABootWaitsForTheTokenRefreshAndConnects) {
  FakeVectorServer server(tls_, kGuid, {.first_call_delay_s = 1.0});
  VectorDriverOptions options;  // the defaults: 0.25 s for each wheel command, 10 s to connect
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, options);
  EXPECT_FALSE(driver.Fault().has_value());
  EXPECT_TRUE(driver.SetWheelSpeeds(0.05, 0.05));
  EXPECT_EQ(server.record().drives.size(), 1u);
}

TEST_F(VectorDriverTest, AFirstCallSlowerThanTheConnectTimeoutSaysWhatTheRobotIsDoing) {
  FakeVectorServer server(tls_, kGuid, {.first_call_delay_s = 2.0});
  VectorDriverOptions options = FastOptions();
  options.connect_timeout_s = 0.3;
  const std::string error = ConnectError(EndpointFor(server, tls_.cert_pem), options);
  EXPECT_NE(error.find("did not answer ProtocolVersion within 0.3 s (connect_timeout_s)"), std::string::npos) << error;
  EXPECT_NE(error.find("refreshes its tokens"), std::string::npos) << error;
  EXPECT_TRUE(server.record().control_requests.empty());
}

TEST_F(VectorDriverTest, AWheelCommandAnsweredTooLateIsSkippedNotAFault) {
  FakeVectorServer server(tls_, kGuid);
  VectorDriverOptions options;  // 0.25 s for each wheel command
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, options);
  server.DelayNextDrives(1, 0.6);  // a Wi-Fi latency spike
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.05));
  EXPECT_FALSE(driver.Fault().has_value());
  ASSERT_TRUE(server.WaitFor([](const FakeVectorServer::Record& r) { return r.drives.size() == 2; }));
}

TEST_F(VectorDriverTest, WheelCommandsFailingLongerThanTheToleranceThrowNamingTheCause) {
  FakeVectorServer server(tls_, kGuid);
  double now_s = 100.0;
  VectorDriverOptions options = FastOptions();
  options.drive_failure_tolerance_s = 1.0;
  options.now_s = [&now_s] { return now_s; };
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, options);

  server.FailNextDrives(2);
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  now_s = 100.6;
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  now_s = 101.5;  // a call that gets through ends the streak
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  EXPECT_EQ(server.record().drives.size(), 1u);

  server.FailNextDrives(3);
  now_s = 102.0;
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  now_s = 102.5;
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  now_s = 103.25;
  try {
    driver.SetWheelSpeeds(0.1, 0.1);
    ADD_FAILURE() << "wheel commands failing for 1.25 s did not throw";
  } catch (const RobotError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("DriveWheels has failed for 1.25 s, 3 calls in a row (drive_failure_tolerance_s 1 s)"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("gRPC status 14"), std::string::npos) << message;
  }
  // The next command starts a new streak, and gets through.
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  EXPECT_EQ(server.record().drives.size(), 2u);
}

TEST_F(VectorDriverTest, ControlGivenBackClearsTheFaultAndTheWheelsStartFromRest) {
  FakeVectorServer server(tls_, kGuid);
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions());
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  server.LoseControl();  // picked up
  ASSERT_TRUE(Eventually([&] { return driver.Fault().has_value(); }));
  EXPECT_THROW(driver.SetWheelSpeeds(0.1, 0.1), RobotError);

  server.GrantControlAgain();  // put down: the robot's behavior ends, the SDK's is active again
  ASSERT_TRUE(Eventually([&] { return !driver.Fault().has_value(); }));
  EXPECT_TRUE(driver.SetWheelSpeeds(0.12, 0.08));
  const FakeVectorServer::Record record = server.record();
  ASSERT_EQ(record.drives.size(), 3u);
  EXPECT_FLOAT_EQ(record.drives[1].left_wheel_mmps(), 0.0f);
  EXPECT_FLOAT_EQ(record.drives[1].right_wheel_mmps(), 0.0f);
  EXPECT_FLOAT_EQ(record.drives[2].left_wheel_mmps(), 120.0f);
  EXPECT_FLOAT_EQ(record.drives[2].right_wheel_mmps(), 80.0f);
  EXPECT_TRUE(record.dropped_drives.empty());
  // Only the first drive after the grant starts from rest.
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
  EXPECT_EQ(server.record().drives.size(), 4u);
}

TEST_F(VectorDriverTest, KeepAlivePingsOnTheControlStreamAreNoFault) {
  FakeVectorServer server(tls_, kGuid, {.keep_alive_period_s = 0.005});
  VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions());
  ASSERT_TRUE(server.WaitFor([](const FakeVectorServer::Record& r) { return r.keep_alives_sent >= 10; }));
  EXPECT_FALSE(driver.Fault().has_value());
  EXPECT_TRUE(driver.SetWheelSpeeds(0.1, 0.1));
}

TEST_F(VectorDriverTest, ClosingReleasesControlAndEndsTheStreamByClosingItsWrites) {
  FakeVectorServer server(tls_, kGuid);
  { VectorDriver driver(EndpointFor(server, tls_.cert_pem), kLimits, FastOptions()); }
  ASSERT_TRUE(server.WaitFor([](const FakeVectorServer::Record& r) { return !r.control_stream_open; }));
  const FakeVectorServer::Record record = server.record();
  EXPECT_EQ(record.control_releases, 1);
  EXPECT_TRUE(record.control_stream_ended_by_client_writes_done);
}

}  // namespace
}  // namespace sam::bridge

// A fake-world station whose robot is a Vector: the VectorDriver talks to the fake gateway, and
// the gateway's wheel commands drive the fake world's robot. Picked up mid-step, the robot takes
// control back (the episode ends); put down while the table is set again, it gives control back,
// and Reset waits for that, so the next episode runs to its end.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "robot_bridge/fake_world/fake_world.h"
#include "robot_bridge/robots/vector_driver.h"
#include "robot_bridge/stations/built_in_stations.h"
#include "robot_bridge/stations/tracked_station.h"
#include "server/sim/environment.h"
#include "tests/robot_bridge/robots/fake_vector_server.h"
#include "tests/robot_bridge/stations/push_script.h"
#include "tests/robot_bridge/stations/small_empty_table.h"

namespace sam::bridge {
namespace {

using sam::testing::ActionTowards;
using testing::CertificateAndKey;
using testing::FakeVectorServer;
using testing::MakeSelfSignedCertificate;

constexpr char kName[] = "Vector-F4KE";
constexpr char kGuid[] = "c3RhdGlvbi10ZXN0";

// The fake world's camera and table, its robot driven through a Vector's gateway.
class VectorInTheFakeWorld final : public StationHardware {
 public:
  explicit VectorInTheFakeWorld(std::unique_ptr<FakeWorld> world)
      : world_(std::move(world)),
        gateway_(tls_, kGuid,
                 {.wheels =
                      [this](double left_m_per_s, double right_m_per_s) {
                        world_->robot().SetWheelSpeeds(left_m_per_s, right_m_per_s);
                      }}),
        driver_(VectorEndpoint{kName, gateway_.address(), tls_.cert_pem, "the test certificate", kGuid},
                world_->robot().limits(), VectorDriverOptions{.connect_timeout_s = 5, .control_grant_timeout_s = 5}) {}

  CameraFrame NextFrame() override { return world_->NextFrame(); }
  RobotDriver& robot() override { return driver_; }
  void BeginEpisode() override { world_->BeginEpisode(); }
  void EndAction() override { world_->EndAction(); }
  std::string Describe() const override { return "the fake world with a Vector behind a fake gateway"; }

  FakeWorld& world() { return *world_; }
  FakeVectorServer& gateway() { return gateway_; }
  VectorDriver& driver() { return driver_; }

 private:
  const CertificateAndKey tls_ = MakeSelfSignedCertificate(kName);
  std::unique_ptr<FakeWorld> world_;
  FakeVectorServer gateway_;
  VectorDriver driver_;
};

// The driver hears the gateway on its own thread: polls `holds` for up to 5 s.
bool Eventually(const std::function<bool()>& holds) {
  for (int i = 0; i < 1000 && !holds(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return holds();
}

TEST(TrackedStationControlTest, ARobotThatLosesAndRegainsControlFinishesItsNextEpisode) {
  SimulatedClock clock;
  StationConfig config;
  config.name = "vector-table";
  config.room = "SmallEmpty";
  FakeWorldOptions options;
  options.frames_per_s = kFakeWorldFramesPerSecond;
  TrackedStationParts parts = FakeWorldStationParts(config, options, clock);
  auto hardware = std::make_unique<VectorInTheFakeWorld>(
      std::unique_ptr<FakeWorld>(static_cast<FakeWorld*>(parts.hardware.release())));
  VectorInTheFakeWorld& vector = *hardware;
  parts.hardware = std::move(hardware);
  TrackedStation station(std::move(parts), clock);
  sim::Environment mirror(sim::PresetConfig("SmallEmpty"));
  StopSignal stop;

  // Episode 1: the robot is picked up half a second into a step.
  vector.world().SetNextTable(sam::testing::SmallEmptyTable({-0.3, 0.0, 0.0}, {{0.3, -0.15, 0.0}}));
  station.Reset(mirror, stop);
  double step_start_s = clock.now_s();
  vector.world().SetBeforeEachFrame([&](FakeWorld&, double now_s) {
    if (now_s - step_start_s > 0.5 && !vector.driver().Fault()) {
      vector.gateway().LoseControl();
      ASSERT_TRUE(Eventually([&] { return vector.driver().Fault().has_value(); }));
    }
  });
  const int across = ActionTowards(mirror.config(), mirror.Scene()->robot, {0.2, 0.0});
  try {
    station.Step(mirror, across, stop);
    FAIL() << "a step went on after the robot took control back";
  } catch (const sim::EpisodeStateError& error) {
    EXPECT_NE(std::string(error.what()).find("took behavior control back"), std::string::npos) << error.what();
  }
  ASSERT_TRUE(vector.driver().Fault().has_value());

  // Episode 2: the table is set again and the robot put down a second into Reset; Reset waits
  // for control to come back instead of starting an episode it cannot drive.
  vector.world().SetNextTable(sam::testing::SmallEmptyTable({0.1, 0.175, 0.0}, {{0.24, 0.175, 0.0}}));
  const double reset_start_s = clock.now_s();
  double granted_at_s = -1.0;
  vector.world().SetBeforeEachFrame([&](FakeWorld&, double now_s) {
    if (granted_at_s < 0 && now_s - reset_start_s > 1.0) {
      granted_at_s = now_s;
      vector.gateway().GrantControlAgain();
    }
  });
  station.Reset(mirror, stop);
  EXPECT_GE(granted_at_s, 0.0) << "Reset did not wait for control";
  EXPECT_FALSE(vector.driver().Fault().has_value());
  const std::size_t drives_before_the_step = vector.gateway().record().drives.size();

  vector.world().SetBeforeEachFrame({});
  const int push = ActionTowards(mirror.config(), mirror.Scene()->robot, {0.44, 0.175});
  const sim::StepInfo info = station.Step(mirror, push, stop).info;
  EXPECT_EQ(info.cubes, 1);
  EXPECT_TRUE(info.done);
  const FakeVectorServer::Record record = vector.gateway().record();
  ASSERT_GT(record.drives.size(), drives_before_the_step + 1);
  EXPECT_FLOAT_EQ(record.drives[drives_before_the_step].left_wheel_mmps(), 0.0f);  // from rest
  EXPECT_FLOAT_EQ(record.drives[drives_before_the_step].right_wheel_mmps(), 0.0f);
  EXPECT_GT(record.drives[drives_before_the_step + 1].left_wheel_mmps(), 0.0f);
}

}  // namespace
}  // namespace sam::bridge

// Claiming and releasing stations: a free one of the room, refusals that name the stations,
// and a release that stops the robot and frees the station.
#include <gtest/gtest.h>

#include "robot_bridge/bridge/station_pool.h"
#include "server/service/service_errors.h"
#include "tests/robot_bridge/bridge/recording_station.h"

namespace sam::bridge {
namespace {

struct TwoRooms {
  std::vector<testing::RecordingStation*> robots;
  std::unique_ptr<StationPool> pool;
};

TwoRooms MakePool() {
  TwoRooms made;
  std::vector<ConfiguredStation> stations;
  for (const auto& [name, room] : std::vector<std::pair<std::string, std::string>>{{"table-1", "SmallEmpty"},
                                                                                   {"table-2", "SmallEmpty"},
                                                                                   {"table-3", "LargeColumns"}}) {
    StationConfig config;
    config.name = name;
    config.room = room;
    auto station = std::make_unique<testing::RecordingStation>(0.0);
    made.robots.push_back(station.get());
    stations.push_back(ConfiguredStation{config, std::move(station)});
  }
  made.pool = std::make_unique<StationPool>(std::move(stations));
  return made;
}

TEST(StationPool, ClaimsAFreeStationOfTheRoomAndRefusesWhenAllAreInUse) {
  TwoRooms made = MakePool();
  EXPECT_EQ(made.pool->Rooms(), (std::vector<std::string>{"SmallEmpty", "LargeColumns"}));
  StationClaim first = made.pool->Claim("SmallEmpty");
  StationClaim second = made.pool->Claim("SmallEmpty");
  EXPECT_EQ(first.config().name, "table-1");
  EXPECT_EQ(second.config().name, "table-2");
  EXPECT_EQ(made.pool->free_count(), 1);
  try {
    made.pool->Claim("SmallEmpty");
    FAIL();
  } catch (const service::CapacityError& error) {
    EXPECT_NE(std::string(error.what()).find("table-1, table-2"), std::string::npos) << error.what();
  }
  first.Release();
  EXPECT_EQ(made.robots[0]->stop_causes(), std::vector<std::string>{"station released"});
  EXPECT_EQ(made.pool->Claim("SmallEmpty").config().name, "table-1");  // released, and released again here
  EXPECT_EQ(made.pool->free_count(), 2);
}

TEST(StationPool, ARoomNoStationHasIsABadRequestNamingTheStations) {
  TwoRooms made = MakePool();
  try {
    made.pool->Claim("SmallDivider");
    FAIL();
  } catch (const service::BadRequestError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'SmallDivider'"), std::string::npos) << message;
    EXPECT_NE(message.find("table-1 (room SmallEmpty), table-2 (room SmallEmpty), table-3 (room LargeColumns)"),
              std::string::npos)
        << message;
  }
  EXPECT_EQ(made.pool->free_count(), 3);
}

TEST(StationPool, AMovedClaimReleasesOnceAndStopAllReachesEveryRobot) {
  TwoRooms made = MakePool();
  {
    StationClaim claim = made.pool->Claim("LargeColumns");
    StationClaim moved = std::move(claim);
    EXPECT_EQ(made.pool->free_count(), 2);
  }
  EXPECT_EQ(made.pool->free_count(), 3);
  EXPECT_EQ(made.robots[2]->stop_causes(), std::vector<std::string>{"station released"});
  made.pool->StopAllRobots("operator stop");
  for (auto* robot : made.robots) EXPECT_EQ(robot->stop_causes().back(), "operator stop");
}

}  // namespace
}  // namespace sam::bridge

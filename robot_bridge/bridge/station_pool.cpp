#include "robot_bridge/bridge/station_pool.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>

#include "server/service/service_errors.h"
#include "server/sim/text_values.h"

namespace sam::bridge {

StationClaim::StationClaim(StationClaim&& other) noexcept : pool_(other.pool_), index_(other.index_) {
  other.pool_ = nullptr;
}

StationClaim& StationClaim::operator=(StationClaim&& other) noexcept {
  if (this != &other) {
    Release();
    pool_ = other.pool_;
    index_ = other.index_;
    other.pool_ = nullptr;
  }
  return *this;
}

StationClaim::~StationClaim() { Release(); }

const StationConfig& StationClaim::config() const {
  assert(pool_);
  return pool_->stations_[index_].config;
}

Station& StationClaim::station() const {
  assert(pool_);
  return *pool_->stations_[index_].station;
}

void StationClaim::StopRobot(const std::string& cause) const {
  assert(pool_);
  pool_->StopRobot(index_, cause);
}

void StationClaim::AttachStopSignal(StopSignal* signal) const {
  assert(pool_);
  std::lock_guard lock(pool_->mutex_);
  pool_->stop_signals_[index_] = signal;
}

void StationClaim::Release() {
  if (pool_ == nullptr) return;
  AttachStopSignal(nullptr);
  pool_->StopRobot(index_, "station released");
  pool_->Release(index_);
  pool_ = nullptr;
}

StationPool::StationPool(std::vector<ConfiguredStation> stations)
    : stations_(std::move(stations)), claimed_(stations_.size(), false), stop_signals_(stations_.size(), nullptr) {
  assert(!stations_.empty());
  for ([[maybe_unused]] const ConfiguredStation& configured : stations_) assert(configured.station);
}

void StationPool::RequireRoom(const std::string& room) const {
  for (const ConfiguredStation& station : stations_) {
    if (station.config.room == room) return;
  }
  std::string all;
  for (const ConfiguredStation& station : stations_) {
    all += (all.empty() ? "" : ", ") + station.config.name + " (room " + station.config.room + ")";
  }
  throw service::BadRequestError("no station of this bridge has room '" + sim::ExcerptForMessage(room) +
                                 "'; its stations: " + all);
}

StationClaim StationPool::Claim(const std::string& room) {
  RequireRoom(room);
  std::lock_guard lock(mutex_);
  std::string matching_busy;
  for (std::size_t index = 0; index < stations_.size(); ++index) {
    if (stations_[index].config.room != room) continue;
    if (!claimed_[index]) {
      claimed_[index] = true;
      spdlog::info("station {} ({}) claimed", stations_[index].config.name, room);
      return StationClaim(this, index);
    }
    matching_busy += (matching_busy.empty() ? "" : ", ") + stations_[index].config.name;
  }
  throw service::CapacityError("every station with room '" + room + "' is in use (" + matching_busy +
                               "); close an instance (CloseEnv) or try later");
}

std::vector<std::string> StationPool::Rooms() const {
  std::vector<std::string> rooms;
  for (const ConfiguredStation& station : stations_) {
    if (std::find(rooms.begin(), rooms.end(), station.config.room) == rooms.end()) {
      rooms.push_back(station.config.room);
    }
  }
  return rooms;
}

int StationPool::free_count() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(std::count(claimed_.begin(), claimed_.end(), false));
}

void StationPool::StopRobot(std::size_t index, const std::string& cause) const {
  spdlog::info("station {}: robot stopped: {}", stations_[index].config.name, cause);
  stations_[index].station->StopRobot(cause);
  std::lock_guard lock(mutex_);
  if (stop_signals_[index] != nullptr) stop_signals_[index]->Raise(cause);
}

void StationPool::StopAllRobots(const std::string& cause) const {
  for (std::size_t index = 0; index < stations_.size(); ++index) StopRobot(index, cause);
}

void StationPool::Release(std::size_t index) {
  std::lock_guard lock(mutex_);
  claimed_[index] = false;
  spdlog::info("station {} released", stations_[index].config.name);
}

}  // namespace sam::bridge

// The stations one bridge serves, and which are claimed: CreateEnv claims a free station whose
// room matches the request; closing the instance (CloseEnv, idle timeout, shutdown) releases
// it, stopping its robot. Every robot stop goes through here, is logged with its cause, and
// raises the stop signal of the claim's instance, so the call driving the robot ends too.
// Thread-safe.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "robot_bridge/bridge/station.h"
#include "robot_bridge/bridge/stop_signal.h"
#include "robot_bridge/config/bridge_config.h"

namespace sam::bridge {

// A station and the config it was made from.
struct ConfiguredStation {
  StationConfig config;
  std::unique_ptr<Station> station;
};

class StationPool;

// One claimed station; releases it when destroyed. Move-only.
class StationClaim {
 public:
  StationClaim(StationClaim&& other) noexcept;
  StationClaim& operator=(StationClaim&& other) noexcept;
  StationClaim(const StationClaim&) = delete;
  StationClaim& operator=(const StationClaim&) = delete;
  ~StationClaim();  // Release()

  const StationConfig& config() const;
  Station& station() const;
  // Stops the robot and logs `cause`; any thread.
  void StopRobot(const std::string& cause) const;
  // From now until Release, every stop of this station's robot raises `signal` (the instance's).
  void AttachStopSignal(StopSignal* signal) const;
  // Stops the robot (cause "station released") and frees the station. Idempotent.
  void Release();

 private:
  friend class StationPool;
  StationClaim(StationPool* pool, std::size_t index) : pool_(pool), index_(index) {}
  StationPool* pool_;  // null once released or moved from
  std::size_t index_;
};

class StationPool {
 public:
  // `stations` must not be empty (the config loader guarantees one at least).
  explicit StationPool(std::vector<ConfiguredStation> stations);
  StationPool(const StationPool&) = delete;
  StationPool& operator=(const StationPool&) = delete;

  // Claims a free station whose room is `room`. Throws service::BadRequestError naming every
  // station and its room when none has that room, service::CapacityError naming the claimed
  // ones when every station of that room is in use.
  StationClaim Claim(const std::string& room);
  // Throws service::BadRequestError naming every station and its room when none has `room`.
  void RequireRoom(const std::string& room) const;

  std::vector<std::string> Rooms() const;  // distinct, in config order
  int size() const { return static_cast<int>(stations_.size()); }
  int free_count() const;
  const StationConfig& config(std::size_t index) const { return stations_[index].config; }

  // Stops the robot of station `index`, raises its claim's stop signal, and logs `cause`.
  void StopRobot(std::size_t index, const std::string& cause) const;
  // Stops every station's robot, claimed or not (an operator's stop; a process shutting down).
  void StopAllRobots(const std::string& cause) const;

 private:
  friend class StationClaim;
  void Release(std::size_t index);

  std::vector<ConfiguredStation> stations_;  // fixed after construction
  mutable std::mutex mutex_;
  std::vector<bool> claimed_;                      // guarded by mutex_
  mutable std::vector<StopSignal*> stop_signals_;  // of the claims; guarded by mutex_
};

}  // namespace sam::bridge

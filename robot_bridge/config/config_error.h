// The robot bridge's one exception type for a config it cannot use (docs/ERRORS.md).
#pragma once

#include "server/sim/config_value.h"

namespace sam::bridge {

// A bridge, station, camera, tag layout, calibration, tracker or robot config, or an option, that
// is malformed or impossible; the message names the file or section, the key, the value and what
// is allowed. What goes wrong while running has its own types (CameraError, RobotError).
//
// Its base is sim::ConfigError, so whatever handles a bad config of the simulation handles the
// bridge's alike: a catch of sim::ConfigError or std::invalid_argument catches it,
// cli::ExitCodeFor makes it exit code 2, and the gRPC layer's StatusFromException answers
// INVALID_ARGUMENT.
class ConfigError : public sim::ConfigError {
 public:
  using sim::ConfigError::ConfigError;
};

}  // namespace sam::bridge

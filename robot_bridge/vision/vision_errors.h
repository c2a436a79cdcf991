// The vision library's own exception type (docs/ERRORS.md): a camera or file that cannot be had
// names the call. A camera section, tag layout, calibration file or option that is malformed or
// impossible is a ConfigError (robot_bridge/config/config_error.h).
#pragma once

#include <stdexcept>
#include <string>

namespace sam::bridge {

// A camera, video file or image folder that cannot be opened or read.
class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sam::bridge

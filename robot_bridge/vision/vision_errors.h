// The vision library's exception types (docs/ERRORS.md): bad input names the file, the entry and
// what is allowed; a camera or file that cannot be had names the call.
#pragma once

#include <stdexcept>
#include <string>

namespace sam::bridge {

// A camera section, tag layout, calibration file or option that is malformed or impossible.
class VisionConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A camera, video file or image folder that cannot be opened or read.
class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sam::bridge

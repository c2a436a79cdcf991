// Headless OpenGL through EGL. One EGL display per process (surfaceless Mesa on a CPU machine,
// the EGL device platform where only that exists, e.g. NVIDIA); one OpenGL 3.3 core context per
// camera, made current only for the duration of a render and released after it, so the context
// ties its camera to no thread (the threading rule: environment_interface.h).
#pragma once

#include <stdexcept>
#include <string>

namespace sam::sim {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class EglContext {
 public:
  EglContext();  // throws RenderError naming the EGL call and error code
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on this thread for the lifetime of the guard.
  class Current {
   public:
    explicit Current(const EglContext& context);
    ~Current();
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;
  };

  // "surfaceless" or "device": which EGL platform the process display uses.
  static std::string PlatformName();

 private:
  void* context_ = nullptr;  // EGLContext
};

}  // namespace sam::sim

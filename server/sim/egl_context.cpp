#include "server/sim/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <mutex>
#include <sstream>
#include <vector>

namespace sam::sim {
namespace {

std::string EglErrorText(const char* call) {
  std::ostringstream message;
  message << call << " failed with EGL error 0x" << std::hex << eglGetError();
  return message.str();
}

struct ProcessDisplay {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig config = nullptr;
  std::string platform;
};

EGLDisplay OpenSurfaceless() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) return EGL_NO_DISPLAY;
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr) == EGL_TRUE) return display;
  return EGL_NO_DISPLAY;
}

EGLDisplay OpenDevice() {
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (query_devices == nullptr || get_platform_display == nullptr) return EGL_NO_DISPLAY;
  EGLint count = 0;
  if (query_devices(0, nullptr, &count) != EGL_TRUE || count == 0) return EGL_NO_DISPLAY;
  std::vector<EGLDeviceEXT> devices(count);
  query_devices(count, devices.data(), &count);
  for (EGLDeviceEXT device : devices) {
    EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr) == EGL_TRUE) return display;
  }
  return EGL_NO_DISPLAY;
}

const ProcessDisplay& GetProcessDisplay() {
  static ProcessDisplay process_display;
  static std::once_flag once;
  static std::string failure;
  std::call_once(once, [] {
    // SAM_EGL_PLATFORM=device prefers the device platform (a GPU); surfaceless Mesa otherwise.
    const char* preference = std::getenv("SAM_EGL_PLATFORM");
    const bool prefer_device = preference != nullptr && std::string(preference) == "device";
    EGLDisplay display = prefer_device ? OpenDevice() : OpenSurfaceless();
    std::string platform = prefer_device ? "device" : "surfaceless";
    if (display == EGL_NO_DISPLAY) {
      display = prefer_device ? OpenSurfaceless() : OpenDevice();
      platform = prefer_device ? "surfaceless" : "device";
    }
    if (display == EGL_NO_DISPLAY) {
      failure = "no EGL display: neither EGL_PLATFORM_SURFACELESS_MESA nor EGL_EXT_platform_device worked (" +
                EglErrorText("eglInitialize") + "); install libegl-mesa0 and libgl1-mesa-dri";
      return;
    }
    const EGLint attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    if (eglChooseConfig(display, attributes, &config, 1, &num_configs) != EGL_TRUE || num_configs == 0) {
      failure = EglErrorText("eglChooseConfig(EGL_OPENGL_BIT)");
      return;
    }
    process_display = ProcessDisplay{display, config, platform};
  });
  if (process_display.display == EGL_NO_DISPLAY) throw RenderError(failure);
  return process_display;
}

}  // namespace

EglContext::EglContext() {
  const ProcessDisplay& process = GetProcessDisplay();
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw RenderError(EglErrorText("eglBindAPI(EGL_OPENGL_API)"));
  const EGLint attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context_ = eglCreateContext(process.display, process.config, EGL_NO_CONTEXT, attributes);
  if (context_ == EGL_NO_CONTEXT) throw RenderError(EglErrorText("eglCreateContext(OpenGL 3.3 core)"));
}

EglContext::~EglContext() {
  if (context_ != nullptr) eglDestroyContext(GetProcessDisplay().display, static_cast<EGLContext>(context_));
}

EglContext::Current::Current(const EglContext& context) {
  const ProcessDisplay& process = GetProcessDisplay();
  eglBindAPI(EGL_OPENGL_API);
  if (eglMakeCurrent(process.display, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context.context_)) !=
      EGL_TRUE) {
    throw RenderError(EglErrorText("eglMakeCurrent"));
  }
}

EglContext::Current::~Current() {
  eglMakeCurrent(GetProcessDisplay().display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

std::string EglContext::PlatformName() { return GetProcessDisplay().platform; }

}  // namespace sam::sim

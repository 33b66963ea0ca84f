#pragma once
// An OpenGL 3.3 core context with no window and no display server, through EGL: what a
// screenshot needs on a cluster's login node or in CI (no DISPLAY, no WAYLAND_DISPLAY). The
// picture is drawn into the view's own framebuffer object (renderer.hpp RenderTarget), so the
// context needs no surface. EGL platforms are tried in this order:
//   1. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): llvmpipe or a Mesa GPU driver;
//   2. the first EGL device (EGL_EXT_platform_device): NVIDIA's driver without X;
//   3. the default display, with a 16x16 pbuffer made current where surfaceless contexts are not
//      supported (EGL_KHR_surfaceless_context).
// Every call, construction and destruction included, must come from the thread that made it.
#include <string>

namespace gridsph::view {

class OffscreenContext {
 public:
  // Makes the context current on this thread. Throws ViewUnavailable, with each platform's
  // reason, when none gives a GL 3.3 core context.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  const std::string& platform() const { return platform_; }  // e.g. "EGL surfaceless (Mesa)"

 private:
  void* display_ = nullptr;  // EGLDisplay, EGLContext, EGLSurface: void* in EGL's own headers
  void* context_ = nullptr;
  void* surface_ = nullptr;
  std::string platform_;
  bool try_display(void* display, const std::string& name, std::string& why);
  void release();  // the context, its surface and the display, if held
};

}  // namespace gridsph::view

#include "view/offscreen_context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

#include <cstring>
#include <vector>

#include "view/view_error.hpp"

namespace gridsph::view {
namespace {

bool has_extension(EGLDisplay d, const char* name) {
  const char* all = eglQueryString(d, EGL_EXTENSIONS);
  if (!all) return false;
  const size_t n = std::strlen(name);
  for (const char* p = all; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == all || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error() { return fmt::format("EGL error 0x{:x}", eglGetError()); }

}  // namespace

bool OffscreenContext::try_display(void* display_handle, const std::string& name, std::string& why) {
  auto d = static_cast<EGLDisplay>(display_handle);
  EGLint major = 0, minor = 0;
  if (d == EGL_NO_DISPLAY || !eglInitialize(d, &major, &minor)) {
    why += fmt::format("; {}: cannot initialise ({})", name, egl_error());
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why += fmt::format("; {}: no desktop OpenGL ({})", name, egl_error());
    eglTerminate(d);
    return false;
  }
  const EGLint config_attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                 EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n_configs = 0;
  const bool configless = has_extension(d, "EGL_KHR_no_config_context") || has_extension(d, "EGL_MESA_configless_context");
  if (!eglChooseConfig(d, config_attrs, &config, 1, &n_configs) || n_configs < 1) {
    config = nullptr;
    if (!configless) {
      why += fmt::format("; {}: no OpenGL pbuffer configuration", name);
      eglTerminate(d);
      return false;
    }
  }
  const EGLint ctx_attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(d, config, EGL_NO_CONTEXT, ctx_attrs);
  if (ctx == EGL_NO_CONTEXT) {
    why += fmt::format("; {}: no OpenGL 3.3 core context ({})", name, egl_error());
    eglTerminate(d);
    return false;
  }
  EGLSurface surface = EGL_NO_SURFACE;
  if (!has_extension(d, "EGL_KHR_surfaceless_context") && config) {
    // The view draws into its own framebuffer object; the pbuffer only makes the context current.
    const EGLint pb_attrs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
    surface = eglCreatePbufferSurface(d, config, pb_attrs);
  }
  if (!eglMakeCurrent(d, surface, surface, ctx)) {
    why += fmt::format("; {}: cannot make the context current ({})", name, egl_error());
    if (surface != EGL_NO_SURFACE) eglDestroySurface(d, surface);
    eglDestroyContext(d, ctx);
    eglTerminate(d);
    return false;
  }
  display_ = d;
  context_ = ctx;
  surface_ = surface;
  if (epoxy_gl_version() < 33) {
    why += fmt::format("; {}: OpenGL {}.{} only", name, epoxy_gl_version() / 10, epoxy_gl_version() % 10);
    release();
    return false;
  }
  platform_ = name;
  return true;
}

void OffscreenContext::release() {
  if (!display_) return;
  auto d = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_) eglDestroySurface(d, static_cast<EGLSurface>(surface_));
  eglDestroyContext(d, static_cast<EGLContext>(context_));
  eglTerminate(d);
  display_ = context_ = surface_ = nullptr;
}

OffscreenContext::OffscreenContext() {
  std::string why;
  const bool platforms = has_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_base");
  if (platforms && has_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless") &&
      try_display(eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                  "EGL surfaceless (Mesa)", why))
    return;
  if (platforms && has_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device") &&
      has_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration")) {
    EGLint n = 0;
    eglQueryDevicesEXT(0, nullptr, &n);
    std::vector<EGLDeviceEXT> devices(size_t(n > 0 ? n : 0));
    if (n > 0 && eglQueryDevicesEXT(n, devices.data(), &n)) {
      for (EGLint i = 0; i < n; ++i)
        if (try_display(eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[size_t(i)], nullptr),
                        fmt::format("EGL device {}", i), why))
          return;
    } else {
      why += "; EGL devices: none";
    }
  }
  if (try_display(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", why)) return;
  throw ViewUnavailable("no offscreen OpenGL 3.3 context through EGL" + why +
                        " (Debian: libegl-mesa0 and libgl1-mesa-dri give one on any machine)");
}

OffscreenContext::~OffscreenContext() { release(); }

}  // namespace gridsph::view

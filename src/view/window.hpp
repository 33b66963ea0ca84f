#pragma once
// One GLFW window with an OpenGL 3.3 core context (functions through libepoxy), and its input;
// or, for a picture nobody watches, no window at all: an EGL context (offscreen_context.hpp).
// Every call, construction and destruction included, must come from the one thread that made it.
#include <functional>
#include <memory>
#include <string>

struct GLFWwindow;

namespace gridsph::view {

class OffscreenContext;

class Window {
 public:
  // visible = false: a picture nobody watches (screenshots). It is drawn with no window through
  // EGL when neither DISPLAY nor WAYLAND_DISPLAY is set, or when GRIDSPH_VIEW_HEADLESS=1; in an
  // invisible window of the display otherwise. Throws ViewUnavailable, with GLFW's or EGL's
  // reason, when neither can be opened.
  Window(int width, int height, const std::string& title, bool visible);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return win_; }  // nullptr when headless
  bool headless() const { return offscreen_ != nullptr; }
  void framebuffer_size(int& w, int& h) const;
  void window_size(int& w, int& h) const;
  bool close_requested() const;
  void swap();
  // Waits for input for at most timeout seconds (0: poll). wake() ends a wait from any thread.
  void wait_events(double timeout);
  static void wake();
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string platform() const;  // "GLFW window" or the EGL platform of a headless one

  // Input, after Dear ImGui has seen it (set by the viewer). key: GLFW key code.
  std::function<void(int key, int mods)> on_key;
  std::function<void(int button, bool down, double x, double y)> on_button;
  std::function<void(double x, double y)> on_move;
  std::function<void(double dy, double x, double y)> on_scroll;

 private:
  GLFWwindow* win_ = nullptr;
  std::unique_ptr<OffscreenContext> offscreen_;
  int width_ = 0, height_ = 0;  // of a headless one (it has no window to ask)
};

}  // namespace gridsph::view

#pragma once
// One GLFW window with an OpenGL 3.3 core context (functions through libepoxy), and its input.
// Every call, construction and destruction included, must come from the one thread that made it.
#include <functional>
#include <string>

struct GLFWwindow;

namespace gridsph::view {

class Window {
 public:
  // visible = false: an invisible window, for offscreen rendering (screenshots) under whatever
  // display exists. Throws ViewUnavailable, with GLFW's reason, when no window can be opened.
  Window(int width, int height, const std::string& title, bool visible);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return win_; }
  void framebuffer_size(int& w, int& h) const;
  void window_size(int& w, int& h) const;
  bool close_requested() const;
  void swap();
  // Waits for input for at most timeout seconds (0: poll). wake() ends a wait from any thread.
  void wait_events(double timeout);
  static void wake();
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

  // Input, after Dear ImGui has seen it (set by the viewer). key: GLFW key code.
  std::function<void(int key, int mods)> on_key;
  std::function<void(int button, bool down, double x, double y)> on_button;
  std::function<void(double x, double y)> on_move;
  std::function<void(double dy, double x, double y)> on_scroll;

 private:
  GLFWwindow* win_ = nullptr;
};

}  // namespace gridsph::view

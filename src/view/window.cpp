#include "view/window.hpp"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <fmt/format.h>

#include <cstdlib>
#include <mutex>

#include "view/offscreen_context.hpp"
#include "view/view_error.hpp"

namespace gridsph::view {
namespace {

std::mutex g_err_mutex;
std::string g_last_error;
void on_glfw_error(int code, const char* what) {
  std::lock_guard lk(g_err_mutex);
  g_last_error = fmt::format("{} (GLFW error 0x{:x})", what ? what : "?", code);
}
std::string last_error() {
  std::lock_guard lk(g_err_mutex);
  return g_last_error.empty() ? std::string("unknown reason") : g_last_error;
}

Window* self(GLFWwindow* w) { return static_cast<Window*>(glfwGetWindowUserPointer(w)); }

void key_cb(GLFWwindow* w, int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (auto* s = self(w); s && s->on_key) s->on_key(key, mods);
}
void char_cb(GLFWwindow* w, unsigned c) { ImGui_ImplGlfw_CharCallback(w, c); }
void button_cb(GLFWwindow* w, int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  if (auto* s = self(w); s && s->on_button) s->on_button(button, action == GLFW_PRESS, x, y);
}
void move_cb(GLFWwindow* w, double x, double y) {
  if (auto* s = self(w); s && s->on_move) s->on_move(x, y);
}
void scroll_cb(GLFWwindow* w, double dx, double dy) {
  ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
  double x, y;
  glfwGetCursorPos(w, &x, &y);
  if (auto* s = self(w); s && s->on_scroll) s->on_scroll(dy, x, y);
}
void enter_cb(GLFWwindow* w, int entered) { ImGui_ImplGlfw_CursorEnterCallback(w, entered); }
void focus_cb(GLFWwindow* w, int focused) { ImGui_ImplGlfw_WindowFocusCallback(w, focused); }

bool set(const char* v) { return v && *v; }

}  // namespace

Window::Window(int width, int height, const std::string& title, bool visible) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const char* force = std::getenv("GRIDSPH_VIEW_HEADLESS");
  if (!visible && ((!set(display) && !set(wayland)) || (force && std::string(force) == "1"))) {
    offscreen_ = std::make_unique<OffscreenContext>();
    width_ = width;
    height_ = height;
    return;
  }
  glfwSetErrorCallback(on_glfw_error);
  if (!set(display) && !set(wayland))
    throw ViewUnavailable("no display: DISPLAY is not set (run under an X server, e.g. Xvfb :99 & DISPLAY=:99)");
  if (!glfwInit())
    throw ViewUnavailable(fmt::format("cannot open the display '{}': {}", display ? display : "", last_error()));
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  win_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!win_) {
    const std::string why = last_error();
    glfwTerminate();
    throw ViewUnavailable(fmt::format("cannot open an OpenGL 3.3 core window on '{}': {}", display ? display : "", why));
  }
  glfwMakeContextCurrent(win_);
  if (epoxy_gl_version() < 33) {
    const int v = epoxy_gl_version();
    glfwDestroyWindow(win_);
    glfwTerminate();
    throw ViewUnavailable(fmt::format("OpenGL {}.{} only; the view needs 3.3", v / 10, v % 10));
  }
  glfwSwapInterval(0);  // the view paces itself; never block the window thread on vsync
  glfwSetWindowUserPointer(win_, this);
  glfwSetKeyCallback(win_, key_cb);
  glfwSetCharCallback(win_, char_cb);
  glfwSetMouseButtonCallback(win_, button_cb);
  glfwSetCursorPosCallback(win_, move_cb);
  glfwSetScrollCallback(win_, scroll_cb);
  glfwSetCursorEnterCallback(win_, enter_cb);
  glfwSetWindowFocusCallback(win_, focus_cb);
}

Window::~Window() {
  if (offscreen_) {
    offscreen_.reset();
    return;
  }
  if (win_) glfwDestroyWindow(win_);
  glfwTerminate();
}

void Window::framebuffer_size(int& w, int& h) const {
  if (!win_) {
    w = width_;
    h = height_;
    return;
  }
  glfwGetFramebufferSize(win_, &w, &h);
}
void Window::window_size(int& w, int& h) const {
  if (!win_) return framebuffer_size(w, h);  // headless: no window, so no HiDPI scale either
  glfwGetWindowSize(win_, &w, &h);
}
bool Window::close_requested() const { return win_ && glfwWindowShouldClose(win_); }
void Window::swap() {
  if (win_) glfwSwapBuffers(win_);
}
void Window::wait_events(double timeout) {
  if (!win_) return;  // headless: no input ever comes
  if (timeout > 0)
    glfwWaitEventsTimeout(timeout);
  else
    glfwPollEvents();
}
void Window::wake() { glfwPostEmptyEvent(); }
std::string Window::platform() const { return offscreen_ ? offscreen_->platform() : std::string("GLFW window"); }
std::string Window::renderer() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return r ? r : "?";
}

}  // namespace gridsph::view

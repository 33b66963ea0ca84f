#pragma once
// The Dear ImGui overlay: a panel at the right edge of the window (kPanelWidth pixels, the
// particles are drawn left of it) with the simulated time, steps/s, particles lost, frames per
// second, the colouring and its colour bar with the range, the keys, and for a replay the time
// slider, play/pause, step and speed. Uses Debian's libimgui (its GLFW and OpenGL 3 backends).
#include <string>

#include "view/colormap.hpp"

struct GLFWwindow;

namespace gridsph::view {

struct OverlayInfo {
  std::string title;
  double t = 0;
  long long step = -1;      // < 0: not shown
  double steps_per_s = -1;  // < 0: not shown
  long long lost = 0;
  double fps = 0;           // 0: not shown (a screenshot)
  size_t particles = 0;
  ColorField field = ColorField::speed;
  FieldRange range;
  bool show_boundary = true;
  std::string status;       // e.g. "paused"
  std::string frame_text;   // e.g. "frame 3 / 23"
};

struct ReplayControls {
  double t_first = 0, t_last = 0;
  double t = 0;             // in/out (slider)
  bool playing = false;     // in/out
  double speed = 0.1;       // in/out: simulated seconds per wall second
  bool step_back = false, step_forward = false, seek = false;  // out
};

class Overlay {
 public:
  static constexpr int kPanelWidth = 220;
  explicit Overlay(GLFWwindow* win);  // nullptr: a headless picture (window.hpp)
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  // One ImGui frame for a framebuffer of w x h; then render() draws it into the bound target.
  void build(const OverlayInfo& info, ReplayControls* replay, int w, int h);
  void render();
  bool wants_mouse() const;

 private:
  bool glfw_ = false;
};

}  // namespace gridsph::view

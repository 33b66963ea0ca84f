#pragma once
// What the live view and the replay share: a window with its overlay, the camera, the renderer
// and the frame on show; the keys that only change the picture (c colouring, b boundary, r reset,
// mouse pan/zoom/orbit) are handled here, the others come back as actions.
#include <memory>
#include <string>
#include <vector>

#include <cstddef>  // snapshot.hpp uses size_t

#include "model/device_frames.hpp"
#include "model/snapshot.hpp"
#include "view/camera.hpp"
#include "view/colormap.hpp"
#include "view/overlay.hpp"

namespace gridsph::view {

class Window;
class ParticleRenderer;
class RenderTarget;

struct ViewFrame {
  Snapshot snap;                 // absolute positions, fluid first
  std::vector<double> distance;  // per particle: distance to double's particle of the same id (compare)
};

class Viewer {
 public:
  enum class Action { toggle_pause, step, step_back, screenshot, quit };

  // dim and spacing (dx) of the case; domain: the box particles must stay in (absolute).
  Viewer(int width, int height, const std::string& title, bool visible, int dim, double spacing,
         const double domain_lo[3], const double domain_hi[3]);
  ~Viewer();

  // The frame to show; the first one fixes the view origin and the framing (camera.hpp).
  void show(const ViewFrame& f);
  bool has_frame() const { return has_frame_; }
  const ViewFrame& frame() const { return frame_; }
  // Frames on the device (model/device_frames.hpp), once show() has fixed the framing: registers
  // the vertex buffer with `src` (throws std::runtime_error where interop is not available).
  void attach_device(DeviceFrameSource* src);
  // The newest staged frame written into the vertex buffer; false when there was none. stats:
  // what the loop said of it.
  bool show_device_frame(LiveStats& stats);
  // Back to host frames (the vertices written last stay on show until the next show()).
  void detach_device();
  bool device_attached() const { return device_ != nullptr; }
  void set_field(ColorField f);
  ColorField field() const { return field_; }

  // Draws the picture (particles and overlay) into the offscreen target; a visible window also
  // shows it. The overlay's colouring fields are filled in here.
  void draw(OverlayInfo info, ReplayControls* replay);
  std::vector<uint8_t> pixels() const;  // of the last draw, rows from the top
  void save_png(const std::string& path) const;
  int width() const;
  int height() const;

  std::vector<Action> take_actions();
  bool needs_redraw() const { return dirty_; }
  void mark_dirty() { dirty_ = true; }
  Window& window() { return *win_; }
  std::string renderer_name() const;
  void finish();  // glFinish: for timing

 private:
  std::unique_ptr<Window> win_;
  std::unique_ptr<Overlay> overlay_;
  std::unique_ptr<ParticleRenderer> renderer_;
  std::unique_ptr<RenderTarget> target_;
  Camera cam_;
  int dim_;
  double spacing_;
  double domain_lo_[3], domain_hi_[3];
  double origin_[3] = {0, 0, 0};
  ViewFrame frame_;
  bool has_frame_ = false, show_boundary_ = true, dirty_ = true;
  DeviceFrameSource* device_ = nullptr;
  bool device_shown_ = false;  // the buffer holds a device frame, not frame_'s vertices
  ColorField field_ = ColorField::speed;
  FieldRange range_;
  std::vector<float> verts_;
  std::vector<Action> actions_;
  int drag_button_ = -1;
  double last_x_ = 0, last_y_ = 0;
  void refill();
  Viewport plot_viewport() const;
  void install_input();
};

}  // namespace gridsph::view

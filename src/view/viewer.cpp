#include "view/viewer.hpp"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "view/png_writer.hpp"
#include "view/renderer.hpp"
#include "view/vertex_fill.hpp"
#include "view/window.hpp"

namespace gridsph::view {

Viewer::Viewer(int width, int height, const std::string& title, bool visible, int dim, double spacing,
               const double domain_lo[3], const double domain_hi[3])
    : dim_(dim), spacing_(spacing) {
  for (int d = 0; d < 3; ++d) {
    domain_lo_[d] = domain_lo[d];
    domain_hi_[d] = domain_hi[d];
  }
  win_ = std::make_unique<Window>(width, height, title, visible);
  overlay_ = std::make_unique<Overlay>(win_->handle());
  renderer_ = std::make_unique<ParticleRenderer>();
  target_ = std::make_unique<RenderTarget>();
  install_input();
}

Viewer::~Viewer() {
  // GL objects go while the context is still there, the window last
  target_.reset();
  renderer_.reset();
  overlay_.reset();
  win_.reset();
}

std::string Viewer::renderer_name() const { return win_->renderer(); }
void Viewer::finish() { glFinish(); }
int Viewer::width() const { return target_->width(); }
int Viewer::height() const { return target_->height(); }

Viewport Viewer::plot_viewport() const {
  int w, h;
  win_->framebuffer_size(w, h);
  Viewport vp;
  vp.w = std::max(1, w - Overlay::kPanelWidth);
  vp.h = std::max(1, h);
  return vp;
}

void Viewer::install_input() {
  win_->on_key = [this](int key, int) {
    switch (key) {
      case GLFW_KEY_SPACE: actions_.push_back(Action::toggle_pause); break;
      case GLFW_KEY_S:
      case GLFW_KEY_RIGHT: actions_.push_back(Action::step); break;
      case GLFW_KEY_LEFT: actions_.push_back(Action::step_back); break;
      case GLFW_KEY_P: actions_.push_back(Action::screenshot); break;
      case GLFW_KEY_Q:
      case GLFW_KEY_ESCAPE: actions_.push_back(Action::quit); break;
      case GLFW_KEY_C: set_field(next_field(field_, has_frame_ && !frame_.distance.empty())); break;
      case GLFW_KEY_B: show_boundary_ = !show_boundary_; break;
      case GLFW_KEY_R: cam_.reset(); break;
      default: break;
    }
    dirty_ = true;
  };
  win_->on_button = [this](int button, bool down, double x, double y) {
    if (down && overlay_->wants_mouse()) return;
    drag_button_ = down ? button : -1;
    last_x_ = x;
    last_y_ = y;
  };
  win_->on_move = [this](double x, double y) {
    if (drag_button_ < 0) return;
    int ww, wh, fw, fh;
    win_->window_size(ww, wh);
    win_->framebuffer_size(fw, fh);
    const double sx = ww > 0 ? double(fw) / ww : 1;
    cam_.drag((x - last_x_) * sx, (y - last_y_) * sx, drag_button_ != GLFW_MOUSE_BUTTON_LEFT, plot_viewport());
    last_x_ = x;
    last_y_ = y;
    dirty_ = true;
  };
  win_->on_scroll = [this](double dy, double x, double y) {
    if (overlay_->wants_mouse()) return;
    int ww, wh, fw, fh;
    win_->window_size(ww, wh);
    win_->framebuffer_size(fw, fh);
    const double sx = ww > 0 ? double(fw) / ww : 1;
    cam_.zoom(std::pow(1.15, dy), x * sx, y * sx, plot_viewport());
    dirty_ = true;
  };
}

std::vector<Viewer::Action> Viewer::take_actions() {
  std::vector<Action> a;
  a.swap(actions_);
  return a;
}

void Viewer::show(const ViewFrame& f) {
  if (device_) throw std::logic_error("view: a host frame while the vertex buffer is the device's");
  frame_.snap.dim = f.snap.dim;
  frame_.snap.t = f.snap.t;
  frame_.snap.step = f.snap.step;
  frame_.snap.n_fluid = f.snap.n_fluid;
  frame_.snap.n_boundary = f.snap.n_boundary;
  frame_.snap.pos = f.snap.pos;  // assignments reuse the capacity
  frame_.snap.vel = f.snap.vel;
  frame_.snap.rho = f.snap.rho;
  frame_.snap.p = f.snap.p;
  frame_.snap.id = f.snap.id;
  frame_.snap.type = f.snap.type;
  frame_.distance = f.distance;
  if (!has_frame_) {
    double lo[3], hi[3];
    bounding_box(frame_.snap, lo, hi);
    for (int d = 0; d < 3; ++d) {
      if (d < dim_ && domain_hi_[d] > domain_lo_[d]) {
        lo[d] = std::max(lo[d], domain_lo_[d]);
        hi[d] = std::min(hi[d], domain_hi_[d]);
      }
      origin_[d] = 0.5 * (lo[d] + hi[d]);
      lo[d] -= origin_[d];
      hi[d] -= origin_[d];
    }
    cam_.frame(dim_, lo, hi);
    if (!(spacing_ > 0)) {  // no dx given: the mean spacing of a uniform fill of the box
      double vol = 1;
      for (int d = 0; d < dim_; ++d) vol *= std::max(hi[d] - lo[d], 1e-12);
      spacing_ = std::pow(vol / double(std::max<size_t>(1, frame_.snap.size())), 1.0 / std::max(1, dim_));
    }
    has_frame_ = true;
  }
  if (field_ == ColorField::distance && frame_.distance.empty()) field_ = ColorField::speed;
  device_shown_ = false;
  refill();
}

namespace {
VertexValue vertex_value(ColorField f) {
  switch (f) {
    case ColorField::pressure: return VertexValue::pressure;
    case ColorField::density: return VertexValue::density;
    default: return VertexValue::speed;  // distance: a compare folder's, never a live run's
  }
}
}  // namespace

void Viewer::attach_device(DeviceFrameSource* src) {
  if (!has_frame_) throw std::logic_error("view: device frames before the first frame fixed the view");
  const size_t n = src->max_particles();
  try {
    src->attach(renderer_->reserve(n), n * kFloatsPerVertex * sizeof(float));
  } catch (...) {
    src->detach();  // whatever part of the attachment was made
    throw;
  }
  device_ = src;
}

bool Viewer::show_device_frame(LiveStats& stats) {
  if (!device_) return false;
  DeviceFrame df;
  if (!device_->write_vertices(vertex_value(field_), origin_, true, df)) return false;
  renderer_->set_counts(df.n_fluid, df.n_boundary);
  range_ = field_range(field_, df.lo, df.hi);
  stats = df.stats;
  device_shown_ = dirty_ = true;
  return true;
}

void Viewer::detach_device() {
  if (!device_) return;
  DeviceFrameSource* src = device_;
  device_ = nullptr;
  src->detach();
}

void Viewer::set_field(ColorField f) {
  if (f == ColorField::distance && (!has_frame_ || frame_.distance.empty())) return;
  if (device_shown_ && !device_) return;  // the device frame on show can no longer be rewritten
  field_ = f;
  DeviceFrame df;
  if (device_shown_) {  // the frame on show, written again in the new colouring
    if (device_->write_vertices(vertex_value(field_), origin_, false, df)) range_ = field_range(field_, df.lo, df.hi);
  } else if (has_frame_) {
    refill();
  }
  dirty_ = true;
}

void Viewer::refill() {
  range_ = fill_vertices(frame_.snap, field_, frame_.distance, origin_, verts_);
  renderer_->upload(verts_, frame_.snap.n_fluid, frame_.snap.n_boundary);
  dirty_ = true;
}

void Viewer::draw(OverlayInfo info, ReplayControls* replay) {
  int w, h;
  win_->framebuffer_size(w, h);
  target_->resize(w, h);
  target_->bind();
  glViewport(0, 0, w, h);
  glClearColor(kBackgroundRgb[0] / 255.f, kBackgroundRgb[1] / 255.f, kBackgroundRgb[2] / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (has_frame_) {
    DrawParams p;
    p.dim = dim_;
    p.range = range_;
    p.spacing = spacing_;
    p.show_boundary = show_boundary_;
    renderer_->draw(cam_, plot_viewport(), p);
  }
  info.field = field_;
  info.range = range_;
  info.particles = has_frame_ ? renderer_->particles() : 0;
  info.show_boundary = show_boundary_;
  if (has_frame_ && !device_shown_ && info.lost == 0) info.lost = count_outside(frame_.snap, domain_lo_, domain_hi_);
  overlay_->build(info, replay, w, h);
  target_->bind();
  glViewport(0, 0, w, h);
  overlay_->render();
  if (!win_->headless()) {  // a headless context has no window to show it in
    target_->blit_to_window();
    win_->swap();
  }
  dirty_ = false;
}

std::vector<uint8_t> Viewer::pixels() const { return target_->read_rgb(); }

void Viewer::save_png(const std::string& path) const {
  write_png(path, target_->width(), target_->height(), target_->read_rgb());
}

}  // namespace gridsph::view

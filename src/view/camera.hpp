#pragma once
// The camera: 2D (and 1D) pan and zoom, 3D orbit about a target. Works in view coordinates
// (positions minus the view origin, see vertex_fill.hpp) and knows nothing of OpenGL.
//
// Framing (documented for the tests): frame(lo, hi) takes a box, in 2D the bounding box of the
// particles of the first frame shown; the view then fits the box enlarged by kMargin (5 %) of its
// size on each side into the plot area, keeping the aspect ratio, centred. So a point (x, y) is
// drawn at pixel column  W/2 + (x - cx) s  and row  H/2 - (y - cy) s  of the plot area (rows from
// the top), with (cx, cy) the box centre and s = min(W / (1.1 w), H / (1.1 h)) pixels per metre,
// until the user pans or zooms ('r' restores it). In 3D the camera looks at the box centre from
// yaw -60 deg, pitch 25 deg, with a 35 deg field of view, far enough for the whole box.
#include <array>

namespace gridsph::view {

struct Viewport {
  int x = 0, y = 0, w = 1, h = 1;  // pixels, OpenGL's convention (x, y from the bottom left)
};

class Camera {
 public:
  static constexpr double kMargin = 0.05;
  static constexpr double kFovY = 35.0;  // degrees (3D)

  void frame(int dim, const double lo[3], const double hi[3]);
  void reset();  // back to the framing
  bool is3d() const { return dim_ == 3; }

  // Mouse: a drag by (dx, dy) pixels (dy down); a zoom by factor about the cursor at (px, py),
  // pixels from the plot area's top left. 2D: pan and zoom; 3D: orbit (left) or pan (right).
  void drag(double dx, double dy, bool pan_3d, const Viewport& vp);
  void zoom(double factor, double px, double py, const Viewport& vp);

  // Column-major 4x4 matrix from view coordinates to clip space for this viewport.
  std::array<float, 16> matrix(const Viewport& vp) const;
  // 2D: pixels per metre. 3D: pixels per metre at unit distance (a sphere of diameter d at
  // distance z spans d * this / z pixels).
  double pixel_scale(const Viewport& vp) const;

 private:
  int dim_ = 2;
  // framing
  double f_centre_[3] = {0, 0, 0}, f_size_[3] = {1, 1, 1};
  // 2D state
  double cx_ = 0, cy_ = 0, zoom_ = 1;
  // 3D state
  double target_[3] = {0, 0, 0}, dist_ = 1, yaw_ = -60, pitch_ = 25, radius_ = 1;
  void eye_basis(double eye[3], double right[3], double up[3], double fwd[3]) const;
};

}  // namespace gridsph::view

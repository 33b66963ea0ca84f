#include "view/camera.hpp"

#include <algorithm>
#include <cmath>

namespace gridsph::view {
namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
void normalise(double v[3]) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0)
    for (int i = 0; i < 3; ++i) v[i] /= n;
}
}  // namespace

void Camera::frame(int dim, const double lo[3], const double hi[3]) {
  dim_ = dim;
  for (int d = 0; d < 3; ++d) {
    f_centre_[d] = 0.5 * (lo[d] + hi[d]);
    f_size_[d] = std::max(hi[d] - lo[d], 0.0);
  }
  // A degenerate box (1D, a single particle): give it a size from its largest extent.
  const double big = std::max({f_size_[0], f_size_[1], f_size_[2], 1e-6});
  for (int d = 0; d < (dim == 3 ? 3 : 2); ++d)
    if (f_size_[d] < 1e-3 * big) f_size_[d] = 0.1 * big;
  reset();
}

void Camera::reset() {
  cx_ = f_centre_[0];
  cy_ = f_centre_[1];
  zoom_ = 1;
  for (int d = 0; d < 3; ++d) target_[d] = f_centre_[d];
  radius_ = 0.5 * std::sqrt(f_size_[0] * f_size_[0] + f_size_[1] * f_size_[1] + f_size_[2] * f_size_[2]);
  dist_ = radius_ * (1 + 2 * kMargin) / std::sin(rad(0.5 * kFovY));
  yaw_ = -60;
  pitch_ = 25;
}

double Camera::pixel_scale(const Viewport& vp) const {
  if (dim_ == 3) return 0.5 * vp.h / std::tan(rad(0.5 * kFovY));
  const double ew = f_size_[0] * (1 + 2 * kMargin), eh = f_size_[1] * (1 + 2 * kMargin);
  return zoom_ * std::min(vp.w / ew, vp.h / eh);
}

void Camera::eye_basis(double eye[3], double right[3], double up[3], double fwd[3]) const {
  const double cp = std::cos(rad(pitch_)), sp = std::sin(rad(pitch_));
  const double dir[3] = {cp * std::cos(rad(yaw_)), cp * std::sin(rad(yaw_)), sp};  // target -> eye
  for (int d = 0; d < 3; ++d) {
    eye[d] = target_[d] + dist_ * dir[d];
    fwd[d] = -dir[d];
  }
  const double zup[3] = {0, 0, 1};
  cross(fwd, zup, right);
  normalise(right);
  cross(right, fwd, up);
}

void Camera::drag(double dx, double dy, bool pan_3d, const Viewport& vp) {
  if (dim_ != 3) {
    const double s = pixel_scale(vp);
    cx_ -= dx / s;
    cy_ += dy / s;
    return;
  }
  if (!pan_3d) {
    yaw_ -= 0.3 * dx;
    pitch_ = std::clamp(pitch_ + 0.3 * dy, -89.0, 89.0);
    return;
  }
  double eye[3], right[3], up[3], fwd[3];
  eye_basis(eye, right, up, fwd);
  const double m_per_px = dist_ / pixel_scale(vp);
  for (int d = 0; d < 3; ++d) target_[d] += (-dx * right[d] + dy * up[d]) * m_per_px;
}

void Camera::zoom(double factor, double px, double py, const Viewport& vp) {
  if (!(factor > 0)) return;
  if (dim_ == 3) {
    dist_ = std::clamp(dist_ / factor, 1e-3 * radius_, 1e3 * radius_);
    return;
  }
  const double s = pixel_scale(vp);
  const double wx = cx_ + (px - 0.5 * vp.w) / s, wy = cy_ - (py - 0.5 * vp.h) / s;
  zoom_ = std::clamp(zoom_ * factor, 1e-3, 1e5);
  const double s2 = pixel_scale(vp);
  cx_ = wx - (px - 0.5 * vp.w) / s2;
  cy_ = wy + (py - 0.5 * vp.h) / s2;
}

std::array<float, 16> Camera::matrix(const Viewport& vp) const {
  std::array<double, 16> m{};
  if (dim_ != 3) {
    const double s = pixel_scale(vp);
    m[0] = 2 * s / vp.w;
    m[5] = 2 * s / vp.h;
    m[10] = 0;  // 2D: depth plays no part
    m[12] = -cx_ * m[0];
    m[13] = -cy_ * m[5];
    m[15] = 1;
  } else {
    double eye[3], right[3], up[3], fwd[3];
    eye_basis(eye, right, up, fwd);
    const double f = 1.0 / std::tan(rad(0.5 * kFovY)), aspect = double(vp.w) / vp.h;
    const double zn = std::max(dist_ - 2 * radius_, 1e-3 * dist_), zf = dist_ + 2 * radius_;
    // view matrix rows: right, up, -fwd; then perspective
    double v[16] = {};
    for (int c = 0; c < 3; ++c) {
      v[c * 4 + 0] = right[c];
      v[c * 4 + 1] = up[c];
      v[c * 4 + 2] = -fwd[c];
    }
    v[12] = -(right[0] * eye[0] + right[1] * eye[1] + right[2] * eye[2]);
    v[13] = -(up[0] * eye[0] + up[1] * eye[1] + up[2] * eye[2]);
    v[14] = fwd[0] * eye[0] + fwd[1] * eye[1] + fwd[2] * eye[2];
    v[15] = 1;
    double p[16] = {};
    p[0] = f / aspect;
    p[5] = f;
    p[10] = (zf + zn) / (zn - zf);
    p[11] = -1;
    p[14] = 2 * zf * zn / (zn - zf);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) {
        double acc = 0;
        for (int k = 0; k < 4; ++k) acc += p[k * 4 + r] * v[c * 4 + k];
        m[size_t(c * 4 + r)] = acc;
      }
  }
  std::array<float, 16> out;
  for (size_t i = 0; i < 16; ++i) out[i] = float(m[i]);
  return out;
}

}  // namespace gridsph::view

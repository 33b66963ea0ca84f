#pragma once
// Cubic spline kernel of the paper, eq. (5), support 2h:
//   W(q) = Cn * { 1 - 3/2 q^2 + 3/4 q^3   (0 <= q < 1)
//               { 1/4 (2 - q)^3           (1 <= q < 2)
//               { 0                       (q >= 2)
// with Cn = 2/(3h) in 1D, 10/(7 pi h^2) in 2D, 1/(pi h^3) in 3D.
// grad W(r) = (dW/dq)(1/h)(r/|r|); we return the scalar F = (dW/dr)/|r| so that grad W = F * r_vec,
// which avoids a square root's division per pair and is finite at r -> 0 (F -> -3 Cn/h^2).
#include "hd.hpp"

namespace gridsph {

template <int D>
constexpr double kernel_norm_unit() {  // Cn * h^D
  return D == 1 ? 2.0 / 3.0 : (D == 2 ? 10.0 / (7.0 * 3.14159265358979323846) : 1.0 / 3.14159265358979323846);
}

template <int D, class T>
struct CubicSpline {
  static constexpr double support_factor = 2;  // support radius / h
  static constexpr const char* name = "cubic";
  T inv_h;     // 1/h
  T cn;        // Cn = kernel_norm_unit<D>() / h^D
  T grad_cn;   // Cn / h^2, the factor of dW/dr / r
  T support2;  // (2h)^2

  static CubicSpline make(double h) {
    CubicSpline k;
    double hd = 1.0;
    for (int d = 0; d < D; ++d) hd *= h;
    k.inv_h = T(1.0 / h);
    k.cn = T(kernel_norm_unit<D>() / hd);
    k.grad_cn = T(kernel_norm_unit<D>() / (hd * h * h));
    k.support2 = T(4.0 * h * h);
    return k;
  }

  // W from the squared distance; branch-free enough to vectorise.
  GRIDSPH_HD T w(T r2) const {
    T q = gsqrt(r2) * inv_h;
    T a = T(2) - q;
    T outer = T(0.25) * a * a * a;
    T inner = T(1) - T(1.5) * q * q + T(0.75) * q * q * q;
    T v = q < T(1) ? inner : outer;
    return q < T(2) ? cn * v : T(0);
  }

  // F(r) = (dW/dr)/r, so that grad_i W(r_ij) = F * r_ij.
  // dW/dq = Cn * (-3q + 9/4 q^2) for q < 1, Cn * (-3/4 (2-q)^2) for 1 <= q < 2.
  // (dW/dr)/r = (dW/dq) / (h * r) = (dW/dq) / (h^2 q); the q < 1 branch divides by q analytically.
  GRIDSPH_HD T grad_factor(T r2) const {
    T q = gsqrt(r2) * inv_h;
    T a = T(2) - q;
    T inner = grad_cn * (T(-3) + T(2.25) * q);
    T qs = q > T(1) ? q : T(1);  // guard the division in the unused branch
    T outer = grad_cn * (T(-0.75) * a * a) / qs;
    T v = q < T(1) ? inner : outer;
    return q < T(2) ? v : T(0);
  }
};

}  // namespace gridsph

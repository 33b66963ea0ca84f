#pragma once
// Quintic spline of Morris et al. (1997), support 3h: with q = r/h,
//   W = a_D [ (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5 ],  each term only where its bracket is positive,
// a_D = 1/(120 h), 7/(478 pi h^2), 1/(120 pi h^3). Smoother than the cubic (C4) at 3.4x its
// neighbours in 2D; its cell size is 3h (the cell list follows support_factor).
// F = (dW/dr)/r = (dW/dq)/(h^2 q). For q < 1 the three terms' derivative is
// a (-120 q + 120 q^3 - 50 q^4): divided by q analytically, finite at r = 0.
#include "core/hd.hpp"
#include "core/physics/wendland.hpp"

namespace gridsph {

template <int D, class T>
struct QuinticSpline {
  static constexpr double support_factor = 3;
  static constexpr const char* name = "quintic";
  T inv_h, cn, grad_cn, support2;

  static constexpr double norm_unit() {
    return D == 1 ? 1.0 / 120.0 : (D == 2 ? 7.0 / (478.0 * detail::kPi) : 1.0 / (120.0 * detail::kPi));
  }
  static QuinticSpline make(double h) { return detail::make_kernel<QuinticSpline, D, T>(h); }
  GRIDSPH_HD_INLINE static T pow5(T x) {
    const T x2 = x * x;
    return x2 * x2 * x;
  }
  GRIDSPH_HD_INLINE static T pow4(T x) {
    const T x2 = x * x;
    return x2 * x2;
  }
  GRIDSPH_HD_INLINE T w(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T a = gmax(T(3) - q, T(0)), b = gmax(T(2) - q, T(0)), c = gmax(T(1) - q, T(0));
    const T v = cn * (pow5(a) - T(6) * pow5(b) + T(15) * pow5(c));
    return r2 < support2 ? v : T(0);  // exactly 0 outside (the root may round q below 3 there)
  }
  GRIDSPH_HD_INLINE T grad_factor(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T inner = T(-120) + T(120) * q * q - T(50) * q * q * q;  // q < 1, already divided by q
    const T qs = q > T(1) ? q : T(1);                              // guard the unused branches' division
    const T a = gmax(T(3) - q, T(0)), b = gmax(T(2) - q, T(0));
    const T outer = (T(-5) * pow4(a) + T(30) * pow4(b)) / qs;      // 1 <= q < 3 (b is 0 past 2)
    const T v = grad_cn * (q < T(1) ? inner : outer);
    return r2 < support2 ? v : T(0);
  }
};

}  // namespace gridsph

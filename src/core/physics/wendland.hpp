#pragma once
// Wendland kernels C2 and C4 (Wendland 1995; the normalisations of Dehnen & Aly 2012), support
// 2h: with q = r/h and s = 1 - q/2,
//   C2:  W = a_D s^4 (1 + 2q)              (2D, 3D)      W = a_1 s^3 (1 + 1.5q)          (1D)
//   C4:  W = a_D s^6 (1 + 3q + 35/12 q^2)  (2D, 3D)      W = a_1 s^5 (1 + 2.5q + 2q^2)   (1D)
// a: C2 5/(8h), 7/(4 pi h^2), 21/(16 pi h^3); C4 3/(4h), 9/(4 pi h^2), 495/(256 pi h^3).
// Unlike the cubic spline they are positive definite in Fourier space, so they do not pair
// particles up at high neighbour counts (Dehnen & Aly 2012): DualSPHysics' default kernel.
// grad_factor returns F = (dW/dr)/r (grad_i W = F r_ij), a polynomial in s and q here: the
// derivative carries a factor q that cancels the division by r analytically.
#include "core/hd.hpp"

namespace gridsph {

namespace detail {
constexpr double kPi = 3.14159265358979323846;
template <int D>
constexpr double h_power(double h) {
  return D == 1 ? h : (D == 2 ? h * h : h * h * h);
}
// The constants every kernel of the list holds (inv_h, cn, grad_cn, support2), from its
// normalisation a_D h^D (K::norm_unit) and its support radius / h (K::support_factor).
template <class K, int D, class T>
K make_kernel(double h) {
  K k;
  const double hd = h_power<D>(h);
  k.inv_h = T(1.0 / h);
  k.cn = T(K::norm_unit() / hd);
  k.grad_cn = T(K::norm_unit() / (hd * h * h));
  k.support2 = T(K::support_factor * K::support_factor * h * h);  // 4.0 h h (9.0 h h): as written before
  return k;
}
}  // namespace detail

template <int D, class T>
struct WendlandC2 {
  static constexpr double support_factor = 2;  // support radius / h
  static constexpr const char* name = "wendland_c2";
  T inv_h, cn, grad_cn, support2;

  static constexpr double norm_unit() {  // a_D h^D
    return D == 1 ? 5.0 / 8.0 : (D == 2 ? 7.0 / (4.0 * detail::kPi) : 21.0 / (16.0 * detail::kPi));
  }
  static WendlandC2 make(double h) { return detail::make_kernel<WendlandC2, D, T>(h); }
  GRIDSPH_HD_INLINE T w(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T s = gmax(T(1) - T(0.5) * q, T(0));
    const T s2 = s * s;
    T v;
    if constexpr (D == 1) v = cn * s2 * s * (T(1) + T(1.5) * q);
    else v = cn * s2 * s2 * (T(1) + T(2) * q);
    return r2 < support2 ? v : T(0);  // exactly 0 outside (the root may round q below 2 there)
  }
  // dW/dq = -5 a q s^3 (2D, 3D), -3 a q s^2 (1D); F = (dW/dq) / (h^2 q).
  GRIDSPH_HD_INLINE T grad_factor(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T s = gmax(T(1) - T(0.5) * q, T(0));
    T v;
    if constexpr (D == 1) v = T(-3) * grad_cn * s * s;
    else v = T(-5) * grad_cn * s * s * s;
    return r2 < support2 ? v : T(0);
  }
};

template <int D, class T>
struct WendlandC4 {
  static constexpr double support_factor = 2;
  static constexpr const char* name = "wendland_c4";
  T inv_h, cn, grad_cn, support2;

  static constexpr double norm_unit() {
    return D == 1 ? 3.0 / 4.0 : (D == 2 ? 9.0 / (4.0 * detail::kPi) : 495.0 / (256.0 * detail::kPi));
  }
  static WendlandC4 make(double h) { return detail::make_kernel<WendlandC4, D, T>(h); }
  GRIDSPH_HD_INLINE T w(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T s = gmax(T(1) - T(0.5) * q, T(0));
    const T s2 = s * s;
    T v;
    if constexpr (D == 1) v = cn * s2 * s2 * s * (T(1) + T(2.5) * q + T(2) * q * q);
    else v = cn * s2 * s2 * s2 * (T(1) + T(3) * q + T(35.0 / 12.0) * q * q);
    return r2 < support2 ? v : T(0);
  }
  // dW/dq = -(14/3) a q s^5 (1 + 2.5 q) (2D, 3D), -3.5 a q s^4 (1 + 2 q) (1D).
  GRIDSPH_HD_INLINE T grad_factor(T r2) const {
    const T q = gsqrt(r2) * inv_h;
    const T s = gmax(T(1) - T(0.5) * q, T(0));
    const T s2 = s * s;
    T v;
    if constexpr (D == 1) v = T(-3.5) * grad_cn * s2 * s2 * (T(1) + T(2) * q);
    else v = T(-14.0 / 3.0) * grad_cn * s2 * s2 * s * (T(1) + T(2.5) * q);
    return r2 < support2 ? v : T(0);
  }
};

}  // namespace gridsph

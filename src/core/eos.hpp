#pragma once
// Tait equation of state, eq. (14): p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma,
// and the matching sound speed c = sqrt(dp/drho) = c0 (rho/rho0)^((gamma-1)/2).
// gamma = 7 (the paper's value) takes an exact multiply-only path; any other gamma uses pow.
// Negative pressure (rho < rho0, at the free surface where the summation density lacks
// neighbours) is clamped to 0 when clamp is set: the fluid then carries no tension, which keeps
// surface particles from clumping (the tensile instability). See docs/physics.md.
// A background pressure pb (physics.background_pressure, 0 by default) is added to every
// pressure: in a flow without a free surface (the Taylor-Green vortex) it keeps the pressure
// positive, and with it the symmetric pressure term repulsive, so the particles do not clump
// where the flow's own pressure is negative. With pb = 0 the arithmetic is the paper's, bit for bit.
#include "hd.hpp"

namespace gridsph {

template <class T>
struct TaitEos {
  T rho0, inv_rho0, B, c0, gamma;
  bool gamma7;
  bool clamp;
  T pb = T(0);

  GRIDSPH_HD T ratio_pow(T x, T e) const {
    if constexpr (sizeof(T) == sizeof(float)) return powf(x, e);
    else return pow(x, e);
  }
  GRIDSPH_HD T pressure(T rho) const {
    const T x = rho * inv_rho0;
    T xg;
    if (gamma7) {
      const T x2 = x * x;
      xg = x2 * x2 * x2 * x;
    } else {
      xg = ratio_pow(x, gamma);
    }
    T p = B * (xg - T(1)) + pb;
    return clamp && p < T(0) ? T(0) : p;
  }
  // The density of pressure p (p > pb - B), the EOS inverted: rho0 ((p - pb) / B + 1)^(1 / gamma).
  GRIDSPH_HD T density(T p) const { return rho0 * ratio_pow((p - pb) / B + T(1), T(1) / gamma); }
  GRIDSPH_HD T sound_speed(T rho) const {
    const T x = rho * inv_rho0;
    if (gamma7) return c0 * x * x * x;
    return c0 * ratio_pow(x, T(0.5) * (gamma - T(1)));
  }
};

}  // namespace gridsph

#pragma once
// Repulsion of a fixed boundary particle on an approaching fluid particle (Monaghan 1994,
// Lennard-Jones form), as an acceleration on the fluid particle:
//   f(r) = D [ (r0/r)^12 - (r0/r)^4 ] r_vec / r^2    for r < r0, 0 otherwise,
// r_vec pointing from the boundary particle to the fluid particle. Written in r^2 only.
#include "hd.hpp"

namespace gridsph {

template <class T>
struct WallRepulsion {
  T D, r0sq;

  // Scalar s such that the acceleration is s * r_vec.
  GRIDSPH_HD T factor(T r2) const {
    const T safe = r2 > T(0) ? r2 : r0sq;  // coincident particles: no direction, no force
    const T x2 = r0sq / safe;              // (r0/r)^2
    const T x4 = x2 * x2;
    const T x12 = x4 * x4 * x4;
    const T s = D * (x12 - x4) / safe;
    return r2 < r0sq && r2 > T(0) ? s : T(0);
  }
};

}  // namespace gridsph

#pragma once
// Monaghan's artificial viscosity, eqs. (8)-(13):
//   mu_ij  = h v_ij . r_ij / (|r_ij|^2 + phi^2)                       (9)  ("phi_ij" in the paper)
//   Pi_ij  = (-alpha cbar_ij mu_ij + beta mu_ij^2) / rhobar_ij   if v_ij . r_ij < 0, else 0   (8)
// with rhobar, cbar the pair means (10), (11). Only approaching pairs are damped.
#include "hd.hpp"

namespace gridsph {

template <class T>
struct ArtificialViscosity {
  T alpha, beta, h, phi2;

  GRIDSPH_HD T mu(T vr, T r2) const { return h * vr / (r2 + phi2); }
  GRIDSPH_HD T pi(T vr, T mu_ij, T cbar, T rhobar) const {
    const T v = (-alpha * cbar * mu_ij + beta * mu_ij * mu_ij) / rhobar;
    return vr < T(0) ? v : T(0);
  }
};

}  // namespace gridsph

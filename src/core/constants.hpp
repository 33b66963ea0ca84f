#pragma once
// The run's constants converted once to a policy's arithmetic type Real; what the per-pair code reads.
#include "boundary_force.hpp"
#include "eos.hpp"
#include "kernel.hpp"
#include "params.hpp"
#include "vec.hpp"
#include "viscosity.hpp"

namespace gridsph {

template <class T, int D>
struct Constants {
  CubicSpline<D, T> kernel;
  TaitEos<T> eos;
  ArtificialViscosity<T> visc;
  WallRepulsion<T> wall;
  Vec<D, T> gravity;
  T wall_visc;  // 1: artificial viscosity against wall particles, 0: free-slip walls
  T mass;
  T h;
  T courant;

  static Constants make(const PhysicsParams& p) {
    Constants c;
    c.kernel = CubicSpline<D, T>::make(p.h);
    c.eos = TaitEos<T>{T(p.rho0), T(1.0 / p.rho0), T(p.B), T(p.c0), T(p.gamma), p.gamma == 7.0,
                       p.clamp_negative_pressure, T(p.p_background)};
    c.visc = ArtificialViscosity<T>{T(p.alpha), T(p.beta), T(p.h), T(p.phi * p.phi)};
    c.wall = WallRepulsion<T>{T(p.wall_D), T(p.wall_r0 * p.wall_r0)};
    for (int d = 0; d < D; ++d) c.gravity[d] = T(p.gravity[d]);
    c.wall_visc = p.wall_viscosity ? T(1) : T(0);
    c.mass = T(p.mass);
    c.h = T(p.h);
    c.courant = T(p.courant);
    return c;
  }
};

}  // namespace gridsph

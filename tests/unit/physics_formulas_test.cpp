// The formulas of the paper against values worked out by hand (in the comments), so that a wrong
// formula cannot pass by agreeing with itself: the Tait equation of state (14), Monaghan's
// artificial viscosity (8)-(13), the wall repulsion, the cubic spline's constants and
// normalisation (5) in 1D/2D/3D, and the computational grid's re-basing of a position (§4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/boundary_force.hpp"
#include "core/eos.hpp"
#include "core/kernel.hpp"
#include "core/precision.hpp"
#include "core/viscosity.hpp"

using namespace gridsph;

namespace {
constexpr double kPi = 3.14159265358979323846;
template <class P>
using Pos1 = typename P::template Pos<1>;
}

// rho0 = 1000, c0 = 20, gamma = 7: B = c0^2 rho0 / 7 = 57142.857142857...
//   p(1010) = B (1.01^7 - 1) = B * 0.0721353521... = 4122.0201204 Pa
//   p(990)  = B (0.99^7 - 1) = -3881.9801196 Pa, or 0 with the clamp
//   c(1010) = c0 (rho/rho0)^((7-1)/2) = 20 * 1.01^3 = 20.60602 m/s
// gamma = 5 (the general pow path): B = 80000, p(1010) = B (1.01^5 - 1) = 4080.804008 Pa,
//   c(1010) = 20 * 1.01^2 = 20.402 m/s.
TEST(Formulas, TaitEquationOfState) {
  const double B7 = 20.0 * 20.0 * 1000.0 / 7.0;
  TaitEos<double> e7{1000.0, 1e-3, B7, 20.0, 7.0, true, false};
  EXPECT_NEAR(e7.pressure(1010.0), 4122.020120400574, 1e-9);
  EXPECT_NEAR(e7.pressure(990.0), -3881.9801196005765, 1e-9);
  EXPECT_EQ(e7.pressure(1000.0), 0.0);
  EXPECT_NEAR(e7.sound_speed(1010.0), 20.60602, 1e-12);
  EXPECT_NEAR(e7.sound_speed(1000.0), 20.0, 1e-15);
  TaitEos<double> clamped = e7;
  clamped.clamp = true;
  EXPECT_EQ(clamped.pressure(990.0), 0.0);
  EXPECT_NEAR(clamped.pressure(1010.0), 4122.020120400574, 1e-9);

  TaitEos<double> e5{1000.0, 1e-3, 80000.0, 20.0, 5.0, false, false};
  EXPECT_NEAR(e5.pressure(1010.0), 4080.804008000012, 1e-9);
  EXPECT_NEAR(e5.sound_speed(1010.0), 20.402, 1e-12);

  // float: the same values to float rounding (relative 1e-6 of p; 1.01^7 - 1 loses ~2 digits).
  TaitEos<float> f7{1000.f, 1e-3f, float(B7), 20.f, 7.f, true, false};
  EXPECT_NEAR(f7.pressure(1010.f), 4122.0201, 4122.0 * 5e-5);
  EXPECT_NEAR(f7.sound_speed(1010.f), 20.60602f, 2e-5);
}

// h = 0.01, phi = 0.1 h (phi^2 = 1e-6), alpha = 1, beta = 2, an approaching pair with
// v_ij . r_ij = -0.5 at |r_ij|^2 = 1e-4, cbar = 20, rhobar = 1000:
//   mu = h vr / (r^2 + phi^2) = 0.01 (-0.5) / 1.01e-4 = -49.504950495...       (9)
//   Pi = (-alpha cbar mu + beta mu^2) / rhobar = (990.099 + 4901.480) / 1000 = 5.8915792569  (8)
// A receding pair (vr > 0) is not damped: Pi = 0.
TEST(Formulas, MonaghanArtificialViscosity) {
  ArtificialViscosity<double> av{1.0, 2.0, 0.01, 1e-6};
  const double mu = av.mu(-0.5, 1e-4);
  EXPECT_NEAR(mu, -49.504950495049506, 1e-12);
  EXPECT_NEAR(av.pi(-0.5, mu, 20.0, 1000.0), 5.891579256935596, 1e-12);
  EXPECT_EQ(av.pi(0.5, av.mu(0.5, 1e-4), 20.0, 1000.0), 0.0);
  EXPECT_NEAR(av.mu(0.5, 1e-4), 49.504950495049506, 1e-12);
}

// D = 5 m^2/s^2, r0 = 0.01 m. At r = r0/2 = 0.005 m: (r0/r)^12 - (r0/r)^4 = 4096 - 16 = 4080,
// |f| = D * 4080 / r = 4.08e6 m/s^2, along r_vec: factor = |f| / r = 8.16e8. Zero at and beyond
// r0 (strictly inside only), and zero for coincident particles (no direction).
TEST(Formulas, WallRepulsion) {
  WallRepulsion<double> w{5.0, 1e-4};
  const double r = 0.005;
  EXPECT_NEAR(w.factor(r * r), 8.16e8, 1e-3);
  EXPECT_NEAR(w.factor(r * r) * r, 4.08e6, 1e-6);
  EXPECT_EQ(w.factor(1e-4), 0.0);
  EXPECT_EQ(w.factor(2e-4), 0.0);
  EXPECT_EQ(w.factor(0.0), 0.0);
  // At r = 0.8 r0: (1.25)^12 - (1.25)^4 = 14.551915228 - 2.44140625 = 12.110508978
  const double r8 = 0.008;
  EXPECT_NEAR(w.factor(r8 * r8) * r8, 5.0 * 12.110508978366852 / r8, 1e-6);
}

// The constants of eq. (5): Cn = 2/(3h), 10/(7 pi h^2), 1/(pi h^3). Shape values
// f(0.5) = 1 - 3/2 (1/4) + 3/4 (1/8) = 0.71875, f(1.5) = (1/4)(1/2)^3 = 0.03125.
TEST(Formulas, CubicSplineConstantsAndValues) {
  const double h = 0.02;
  const auto k1 = CubicSpline<1, double>::make(h);
  const auto k2 = CubicSpline<2, double>::make(h);
  const auto k3 = CubicSpline<3, double>::make(h);
  EXPECT_NEAR(k1.cn, 2.0 / (3.0 * h), 1e-12);
  EXPECT_NEAR(k2.cn, 10.0 / (7.0 * kPi * h * h), 1e-9);
  EXPECT_NEAR(k3.cn, 1.0 / (kPi * h * h * h), 1e-6);
  for (const auto& [q, f] : {std::pair{0.5, 0.71875}, std::pair{1.5, 0.03125}}) {
    const double r2 = q * q * h * h;
    EXPECT_NEAR(k1.w(r2), k1.cn * f, 1e-12 * k1.cn) << q;
    EXPECT_NEAR(k2.w(r2), k2.cn * f, 1e-12 * k2.cn) << q;
    EXPECT_NEAR(k3.w(r2), k3.cn * f, 1e-12 * k3.cn) << q;
  }
}

// Normalisation by hand: the shape's moments are int_0^2 f = 3/4, int_0^2 f q = 7/20,
// int_0^2 f q^2 = 1/4, so int W = Cn h^D * {2 * 3/4, 2 pi * 7/20, 4 pi * 1/4} = 1 in 1D, 2D, 3D.
// Here the kernel itself is integrated radially (Simpson, 20000 intervals: error ~1e-15).
template <int D>
double radial_integral(double h) {
  const auto k = CubicSpline<D, double>::make(h);
  const int n = 20000;
  const double R = 2 * h, dr = R / n;
  auto f = [&](double r) {
    const double w = k.w(r * r);
    return D == 1 ? 2 * w : (D == 2 ? 2 * kPi * r * w : 4 * kPi * r * r * w);
  };
  double s = f(0) + f(R);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(i * dr);
  return s * dr / 3;
}
TEST(Formulas, CubicSplineIntegratesToOne) {
  EXPECT_NEAR(radial_integral<1>(0.013), 1.0, 1e-10);
  EXPECT_NEAR(radial_integral<2>(0.013), 1.0, 1e-10);
  EXPECT_NEAR(radial_integral<3>(0.013), 1.0, 1e-10);
}

// The computational grid (§4): a position is a cell index and a float offset from the cell's
// lower corner, 0 <= offset < cell_size always, and the absolute position is unchanged by the
// re-basing to the offset's float rounding (half an ulp of the cell size at most).
template <class P>
void check_rebase() {
  GridFrame<1> g;
  g.origin[0] = 571.5;  // far from the origin on purpose: offsets stay small
  g.cell_size = 0.0046484375;
  g.inv_cell_size = 1.0 / g.cell_size;
  g.n[0] = 1000;
  const double tol = 0.5 * std::numeric_limits<float>::epsilon() * g.cell_size;
  const double cs = g.cell_size;
  const double xs[] = {571.5, 571.5 + cs, 571.5 + 7 * cs, 571.5 + 7 * cs - 1e-12, 571.5 + 7 * cs + 1e-12,
                       571.5 + 3.25 * cs, 571.5 + 0.999999999 * cs, 571.5 + 1234.5678 * cs};
  for (double x : xs) {
    Vec<1, double> xd{{x}};
    const auto p = P::template from_double<1>(xd, g);
    EXPECT_GE(p.o[0], 0.0f) << x;
    EXPECT_LT(double(p.o[0]), cs) << x;
    EXPECT_NEAR(P::template to_double<1>(p, g)[0], x, tol) << x;
    // The cell is the one that holds x (up to the rounding at a face).
    EXPECT_NEAR(double(p.c[0]), std::floor((x - g.origin[0]) / cs), 1.0) << x;
  }
  // Moving across several cells in one step, both ways, re-bases into the new cell.
  Vec<1, double> x0{{571.5 + 2.5 * cs}};
  auto p = P::template from_double<1>(x0, g);
  Vec<1, typename P::Vel> v{{typename P::Vel(3.0 * cs)}};
  P::template advance<1>(p, v, 1.0, g);  // + 3 cells
  EXPECT_EQ(p.c[0], 5);
  EXPECT_NEAR(double(p.o[0]), 0.5 * cs, tol);
  v[0] = typename P::Vel(-4.75 * cs);
  P::template advance<1>(p, v, 1.0, g);  // - 4.75 cells: 5.5 -> 0.75
  EXPECT_EQ(p.c[0], 0);
  EXPECT_NEAR(double(p.o[0]), 0.75 * cs, 2 * tol);
  // An offset that rounds up onto the far face in float moves on to the next cell at offset 0.
  Pos1<P> q;
  q.c[0] = 3;
  q.o[0] = 0.0f;
  const double just_below = cs * (1 - 1e-12);  // float(just_below) == float(cs) >= cs
  P::template rebase<1>(q, 0, 3, just_below, g);
  EXPECT_LT(double(q.o[0]), cs);
  EXPECT_NEAR(P::template to_double<1>(q, g)[0], g.origin[0] + 3 * cs + just_below, tol);
}
TEST(Formulas, GridRebaseKeepsOffsetInsideItsCell) {
  check_rebase<GridPolicy>();
  check_rebase<GridFloatPolicy>();
}

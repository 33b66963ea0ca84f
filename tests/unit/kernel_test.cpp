// Cubic spline kernel, eq. (5): normalisation in 1D/2D/3D and gradient against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kernel.hpp"

using namespace gridsph;

namespace {

// Integral of W over R^D by the midpoint rule on a fine grid covering the support.
template <int D, class T>
double integral(double h, int per_axis) {
  const auto k = CubicSpline<D, T>::make(h);
  const double L = 2.0 * h, step = 2.0 * L / per_axis;
  double sum = 0;
  int idx[3] = {0, 0, 0};
  long total = 1;
  for (int d = 0; d < D; ++d) total *= per_axis;
  for (long n = 0; n < total; ++n) {
    long r = n;
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      idx[d] = int(r % per_axis);
      r /= per_axis;
      const double x = -L + (idx[d] + 0.5) * step;
      r2 += x * x;
    }
    sum += double(k.w(T(r2)));
  }
  return sum * std::pow(step, D);
}

}  // namespace

TEST(Kernel, IntegratesToOneIn1D2D3D) {
  EXPECT_NEAR((integral<1, double>(0.013, 4000)), 1.0, 1e-6);
  EXPECT_NEAR((integral<2, double>(0.013, 800)), 1.0, 1e-5);
  EXPECT_NEAR((integral<3, double>(0.013, 160)), 1.0, 2e-4);
  // float: the same sums with per-point float kernel values; tolerance set by float rounding.
  EXPECT_NEAR((integral<1, float>(0.013f, 4000)), 1.0, 1e-5);
  EXPECT_NEAR((integral<2, float>(0.013f, 800)), 1.0, 1e-4);
  EXPECT_NEAR((integral<3, float>(0.013f, 160)), 1.0, 5e-4);
}

TEST(Kernel, ValuesAtKnots) {
  const double h = 0.5;
  const auto k = CubicSpline<2, double>::make(h);
  const double cn = 10.0 / (7.0 * M_PI * h * h);
  EXPECT_DOUBLE_EQ(k.w(0.0), cn);
  EXPECT_NEAR(k.w(h * h), cn * 0.25, 1e-14);  // q = 1: both branches give 1/4
  EXPECT_EQ(k.w(4 * h * h), 0.0);             // q = 2: outside
  EXPECT_EQ(k.w(5 * h * h), 0.0);
}

TEST(Kernel, GradientMatchesFiniteDifference) {
  const double h = 0.02;
  const auto k3 = CubicSpline<3, double>::make(h);
  for (double q = 0.05; q < 1.99; q += 0.0731) {
    const double r = q * h, e = 1e-7 * h;
    const double dwdr = (k3.w((r + e) * (r + e)) - k3.w((r - e) * (r - e))) / (2 * e);
    // grad_factor * r is dW/dr.
    EXPECT_NEAR(k3.grad_factor(r * r) * r, dwdr, 1e-6 * std::abs(k3.cn / h)) << "q=" << q;
  }
  EXPECT_EQ(k3.grad_factor(4.0 * h * h), 0.0);
  EXPECT_TRUE(std::isfinite(k3.grad_factor(0.0)));
}

// Every kernel of the list (core/physics/kernel_list.hpp) in 1D, 2D and 3D: integrates to one,
// its gradient factor is the derivative of W (finite differences), it vanishes at its support
// and its support is what support_factor says.
#include <gtest/gtest.h>

#include <cmath>

#include "core/physics/kernel_list.hpp"

using namespace gridsph;

namespace {

// Integral of W over R^D: the radial integral of W times the sphere's surface, by Simpson's rule.
template <int D, class K>
double integral(const K& k, double support) {
  const int n = 20000;
  const double step = support / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = i * step;
    const double surface = D == 1 ? 2.0 : (D == 2 ? 2 * M_PI * r : 4 * M_PI * r * r);
    const double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += wgt * surface * double(k.w(r * r));
  }
  return sum * step / 3;
}

template <int D, template <int, class> class Kernel>
void check_kernel() {
  const double h = 0.013;
  const auto k = Kernel<D, double>::make(h);
  const double support = Kernel<D, double>::support_factor * h;
  SCOPED_TRACE((::testing::Message() << Kernel<D, double>::name << " in " << D << "D"));
  EXPECT_NEAR(integral<D>(k, support), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(double(k.support2), support * support);
  // 0 just outside (at the support itself the paper's cubic may round q = 2 down and give 1e-46)
  EXPECT_EQ(k.w(1.0000001 * support * support), 0.0);
  EXPECT_EQ(k.grad_factor(1.0000001 * support * support), 0.0);
  EXPECT_EQ(k.w(1.1 * support * support), 0.0);
  EXPECT_GT(k.w(0.0), 0.0);
  for (double q = 0.03; q < Kernel<D, double>::support_factor - 0.01; q += 0.0917) {
    const double r = q * h, e = 1e-7 * h;
    const double dwdr = (k.w((r + e) * (r + e)) - k.w((r - e) * (r - e))) / (2 * e);
    EXPECT_NEAR(k.grad_factor(r * r) * r, dwdr, 1e-6 * std::abs(k.w(0.0)) / h) << "q = " << q;
    EXPECT_LT(k.grad_factor(r * r), 0.0) << "q = " << q;  // monotone decreasing inside the support
  }
  // float: the same values to float rounding
  const auto kf = Kernel<D, float>::make(float(h));
  for (double q = 0.0; q < Kernel<D, double>::support_factor; q += 0.137) {
    const double r2 = q * q * h * h;
    EXPECT_NEAR(double(kf.w(float(r2))), k.w(r2), 1e-5 * k.w(0.0)) << "q = " << q;
  }
  // F at r = 0 is finite (the q < 1 branch divides by q analytically)
  EXPECT_TRUE(std::isfinite(k.grad_factor(0.0)));
}

}  // namespace

TEST(KernelList, EveryKernelIntegratesToOneAndItsGradientIsItsDerivative) {
#define GRIDSPH_CHECK_KERNEL(key, Type) \
  check_kernel<1, Type>();              \
  check_kernel<2, Type>();              \
  check_kernel<3, Type>();
  GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_CHECK_KERNEL)
#undef GRIDSPH_CHECK_KERNEL
}

TEST(KernelList, RunTimeDispatchGivesTheKernelOfThatKind) {
  EXPECT_EQ(kernel_support_factor(KernelKind::cubic), 2.0);
  EXPECT_EQ(kernel_support_factor(KernelKind::wendland_c2), 2.0);
  EXPECT_EQ(kernel_support_factor(KernelKind::quintic), 3.0);
  EXPECT_STREQ(kernel_name(KernelKind::wendland_c4), "wendland_c4");
  const double h = 0.01;
  const double w = with_kernel<2, double>(KernelKind::wendland_c2, h, [](auto k) { return k.w(0.0); });
  EXPECT_DOUBLE_EQ(w, 7.0 / (4.0 * M_PI * h * h));  // Dehnen & Aly (2012), support 2h
  const double c = with_kernel<3, double>(KernelKind::cubic, h, [](auto k) { return k.w(0.0); });
  EXPECT_DOUBLE_EQ(c, 1.0 / (M_PI * h * h * h));  // the paper's eq. (5)
}

#pragma once
// The one list of smoothing kernels. A kernel is a type with make(h), w(r^2), grad_factor(r^2)
// (= (dW/dr)/r), support2 and the constants support_factor (support radius / h) and name; adding
// one is a header beside these and one line in GRIDSPH_FOR_EACH_KERNEL. The kernel is a template
// argument of the pair passes (a per-pair branch on it would keep them from vectorising) and a
// run-time value everywhere else: with_kernel turns the one into the other.
#include "core/kernel.hpp"
#include "core/physics/quintic_spline.hpp"
#include "core/physics/wendland.hpp"

namespace gridsph {

#define GRIDSPH_FOR_EACH_KERNEL(X) \
  X(cubic, CubicSpline)            \
  X(wendland_c2, WendlandC2)       \
  X(wendland_c4, WendlandC4)       \
  X(quintic, QuinticSpline)

enum class KernelKind : int {
#define GRIDSPH_KERNEL_ENUM(key, Type) key,
  GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_KERNEL_ENUM)
#undef GRIDSPH_KERNEL_ENUM
};

// fn(kernel) with the kernel of that kind for dimension D and arithmetic T, made for h.
template <int D, class T, class Fn>
decltype(auto) with_kernel(KernelKind kind, double h, Fn&& fn) {
  switch (kind) {
#define GRIDSPH_KERNEL_CASE(key, Type) \
  case KernelKind::key: return fn(Type<D, T>::make(h));
    GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_KERNEL_CASE)
#undef GRIDSPH_KERNEL_CASE
  }
  return fn(CubicSpline<D, T>::make(h));
}

// The same for a dimension known at run time.
template <class T, class Fn>
decltype(auto) with_kernel_dim(KernelKind kind, int dim, double h, Fn&& fn) {
  if (dim == 1) return with_kernel<1, T>(kind, h, fn);
  if (dim == 2) return with_kernel<2, T>(kind, h, fn);
  return with_kernel<3, T>(kind, h, fn);
}

inline double kernel_support_factor(KernelKind kind) {
  return with_kernel<2, double>(kind, 1.0, [](auto k) { return decltype(k)::support_factor; });
}
inline const char* kernel_name(KernelKind kind) {
  return with_kernel<2, double>(kind, 1.0, [](auto k) { return decltype(k)::name; });
}

}  // namespace gridsph

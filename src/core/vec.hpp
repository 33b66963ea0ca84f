#pragma once
// Small fixed-size vector for D = 1, 2, 3. Plain aggregate so it lives in registers on the GPU
// and vectorises on the CPU; no constructors, no heap.
#include "hd.hpp"

namespace gridsph {

template <int D, class T>
struct Vec {
  T v[D];
  GRIDSPH_HD T& operator[](int i) { return v[i]; }
  GRIDSPH_HD const T& operator[](int i) const { return v[i]; }
};

template <int D, class T>
GRIDSPH_HD Vec<D, T> zero_vec() {
  Vec<D, T> r;
  for (int d = 0; d < D; ++d) r[d] = T(0);
  return r;
}

template <class U, int D, class T>
GRIDSPH_HD Vec<D, U> vec_cast(const Vec<D, T>& a) {
  Vec<D, U> r;
  for (int d = 0; d < D; ++d) r[d] = static_cast<U>(a[d]);
  return r;
}

template <int D, class T>
GRIDSPH_HD Vec<D, T> operator+(const Vec<D, T>& a, const Vec<D, T>& b) {
  Vec<D, T> r;
  for (int d = 0; d < D; ++d) r[d] = a[d] + b[d];
  return r;
}
template <int D, class T>
GRIDSPH_HD Vec<D, T> operator-(const Vec<D, T>& a, const Vec<D, T>& b) {
  Vec<D, T> r;
  for (int d = 0; d < D; ++d) r[d] = a[d] - b[d];
  return r;
}
template <int D, class T>
GRIDSPH_HD Vec<D, T> operator*(T s, const Vec<D, T>& a) {
  Vec<D, T> r;
  for (int d = 0; d < D; ++d) r[d] = s * a[d];
  return r;
}
template <int D, class T>
GRIDSPH_HD T dot(const Vec<D, T>& a, const Vec<D, T>& b) {
  T s = a[0] * b[0];
  for (int d = 1; d < D; ++d) s += a[d] * b[d];
  return s;
}

}  // namespace gridsph

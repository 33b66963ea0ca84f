#pragma once
// SIMD chunks over a candidate row, for the CPU's pair loops (half_stencil.hpp): the per-pair
// physics of interaction.hpp evaluated for every candidate of a row in SIMD lanes instead of one
// candidate at a time behind a branch.
//
// A row of candidate cells is a contiguous particle range [b, e) of 12 to 24 particles in 2D, too
// short for a plain SIMD loop (its remainder runs scalar). So the range is walked in chunks of
// exactly W lanes, the lanes past e masked (they read particles of other cells: valid memory,
// and at the arrays' end the last particle again). Every chunk runs the same loop body: a second
// copy for the last chunk (a scalar tail, or a clamped one) is compiled on its own, may contract
// a*b+c into FMAs differently, and then a valid lane rounds differently depending on where its
// row lies in the arrays, which is what differs between one process and the processes of a
// decomposed run. (Measured on the 2D dam break, 1 thread: the single body is also about twice
// as fast as the main loop plus a clamped tail.) Each lane keeps its own partial sums, added up
// in lane order at the end.
//
// The order of every addition is fixed by the code, never by the thread count or the process
// count.
#include "core/hd.hpp"

namespace gridsph::cpu {

// Calls pair(lane, j, valid) for j in [b, e) in chunks of W lanes; `valid` is false for the
// padding lanes of the last chunk. n is the length of the arrays behind j.
template <int W, class Pair>
inline void for_row_chunks(int b, int e, int n, Pair&& pair) {
  const int last = n - 1;
  for (int jb = b; jb < e; jb += W) {
#pragma omp simd
    for (int l = 0; l < W; ++l) pair(l, gmin(jb + l, last), jb + l < e);
  }
}

template <int W, class Real>
inline Real lane_sum(const Real (&v)[W]) {
  Real s = v[0];
  for (int l = 1; l < W; ++l) s += v[l];
  return s;
}

template <int W, class Real>
inline Real lane_max(const Real (&v)[W]) {
  Real s = v[0];
  for (int l = 1; l < W; ++l) s = gmax(s, v[l]);
  return s;
}

}  // namespace gridsph::cpu

#pragma once
// SIMD chunks over a candidate row, for the CPU's pair loops (half_stencil.hpp): the per-pair
// physics of interaction.hpp evaluated for every candidate of a row in SIMD lanes instead of one
// candidate at a time behind a branch.
//
// A row of candidate cells is a contiguous particle range [b, e) of 12 to 24 particles in 2D, too
// short for a plain SIMD loop (its remainder runs scalar). So the range is walked in chunks of
// exactly W lanes, the lanes past e masked (they read particles of other cells: valid memory);
// only where a chunk would run past the end of the arrays does the rest go one by one. Each lane
// keeps its own partial sums, added up in lane order at the end.
//
// The tail loop is a second compiled copy of the pair code. With FMA contraction the compiler may
// contract a*b+c differently in the two copies, and then a valid lane rounds differently
// depending on where its row lies in the arrays: at the arrays' end in one process of a
// decomposed run, in the middle in a single process. So the file that instantiates these loops
// (src/cpu/cpu_solver.cpp) is compiled with -ffp-contract=off (CMakeLists.txt): every copy then
// rounds as IEEE arithmetic says, and a decomposed run is bit-identical to a single process in
// every mode. Measured (dsph2d, 1 thread, interleaved medians of 3): single -13 %, grid -7 %,
// double -4 % against contraction; one loop body with every chunk's reads clamped instead
// (gathers) was 2.7x slower.
//
// The order of every addition is fixed by the code, never by the thread count or the process
// count.
#include "core/hd.hpp"

// Region markers for llvm-mca (bench/mca/pair_loops_mca.py compiles the row loops to assembly
// for several CPUs with GRIDSPH_MCA_MARKERS defined and reads the marked code's predicted
// throughput). Empty in every build of the program.
#ifdef GRIDSPH_MCA_MARKERS
#define GRIDSPH_MCA_MARK(text) asm volatile("# LLVM-MCA-" text)
#else
#define GRIDSPH_MCA_MARK(text)
#endif

namespace gridsph::cpu {

// Calls pair(lane, j, valid) for j in [b, e) in chunks of W lanes, skipping the chunks where no
// valid lane is within reach; `valid` is false for the padding lanes of the last chunk, and n is
// the length of the arrays behind j. near(l, j) computes what lane l needs of candidate j (the
// caller may keep it per lane) and says whether j is within reach (r < 2h, or the wall force's
// r0). pair(l, j, valid) then runs for every lane of the chunks with a lane within reach; in the
// tail, only for the candidates within reach.
//
// Results are those of running every chunk, bit for bit: a candidate out of reach adds exact
// zeros (W, grad W, the wall force and |mu| are 0 there), and every accumulator starts at +0 and
// is never -0 (+0 + -0 = +0, and x + -x = +0 in round-to-nearest), so x + 0 = x and x - 0 = x for
// all of them. (A non-finite neighbour out of reach no longer turns the sum into NaN; the GPU's
// loop skips those candidates too.) About half the candidates of a half stencil are out of reach,
// many in whole chunks.
template <int W, class Near, class Pair>
inline void for_row_chunks_near(int b, int e, int n, Near&& near, Pair&& pair) {
  int jb = b;
  for (; jb < e && jb + W <= n; jb += W) {
    int any = 0;  // near() must run for every lane (it fills the lane's data): no short circuit
    GRIDSPH_MCA_MARK("BEGIN near");
#pragma omp simd reduction(| : any)
    for (int l = 0; l < W; ++l) any |= int(near(l, jb + l)) & int(jb + l < e);
    GRIDSPH_MCA_MARK("END near");
    if (!any) continue;
    GRIDSPH_MCA_MARK("BEGIN pair");
#pragma omp simd
    for (int l = 0; l < W; ++l) pair(l, jb + l, jb + l < e);
    GRIDSPH_MCA_MARK("END pair");
  }
  for (int j = jb; j < e; ++j)
    if (near(j - jb, j)) pair(j - jb, j, true);  // e - jb < W here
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

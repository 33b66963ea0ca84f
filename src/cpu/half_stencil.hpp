#pragma once
// The CPU's symmetric pair loop: every fluid-fluid pair is evaluated once, by the particle that
// comes first in cell order, and its contribution is added to both particles (Newton's third
// law: W and mu are symmetric in i and j, the momentum term antisymmetric, and the policies'
// pair vectors are exactly antisymmetric in IEEE arithmetic, r_ji = -r_ij). That halves the
// fluid-fluid pair work of both passes. Wall pairs stay one-sided gathers (walls do not move).
//
// Which pairs: for particle i in cell c, its forward half stencil is the rest of its own cell
// after i plus the neighbour cells whose linear index is greater than c's (cells are numbered x
// fastest): in its own row the range [i + 1, end of cell x + 1), and the full 3-cell rows above
// it. The per-pair physics is the same as everywhere (kernel.w, fluid_pair, wall_pair,
// finish_force), evaluated in SIMD chunks of W lanes (row_chunks.hpp).
//
// Determinism without atomics: a layer is the set of cells with the same index on the last axis
// (a row of cells in 2D, a slab in 3D, a cell in 1D). A particle's forward stencil lies in its own
// layer and the next one. Each layer is processed whole by one thread (a contiguous share of the
// layers per thread, thread_partition.hpp), in particle order, and
// every particle has two accumulators: `own`, which only its own layer's pass writes, and
// `from_prev`, which only the previous layer's pass writes. So no two threads ever write the
// same value, each accumulator receives its contributions in an order fixed by the particle
// order alone, and the total own + from_prev is the same for any thread count and schedule.
#include "core/constants.hpp"
#include "core/interaction.hpp"
#include "core/neighbour_rows.hpp"
#include "core/particle_view.hpp"
#include "core/precision.hpp"
#include "cpu/row_chunks.hpp"
#include "cpu/thread_partition.hpp"

namespace gridsph::cpu {

// The forward half stencil of the particles of cell c as contiguous ranges, each flagged with
// whether it lies in the next layer, computed once per cell: for particle i the rest of its own
// row, [i + 1, own_end) (own_end: the end of cell x + 1; in 1D the end of cell c itself, since
// there cell x + 1 is the next layer), then the ranges in `rest` (each full row whose (z, y)
// offset is lexicographically positive; in 1D cell x + 1). `wall` holds the cell's 3^(D-1) rows
// of boundary candidates (all of them: wall pairs are one-sided).
template <int D>
struct ForwardRows {
  static constexpr int kMax = RowRanges<D>::kMax + 1;
  int count = 0;
  int32_t begin[kMax];
  int32_t end[kMax];
  bool next_layer[kMax];
  void add(int32_t b, int32_t e, bool next) {
    if (e <= b) return;
    begin[count] = b;
    end[count] = e;
    next_layer[count] = next;
    ++count;
  }
};

template <int D>
struct CellRows {
  int32_t own_end;
  ForwardRows<D> rest;
  RowRanges<D> wall;
};

template <int D>
inline CellRows<D> cell_rows(const GridFrame<D>& g, const Vec<D, int32_t>& c, const int32_t* start,
                             const int32_t* wall_start) {
  CellRows<D> r;
  r.wall.count = 0;
  if (wall_start) r.wall = candidate_rows<D>(g, c, wall_start);
  const int32_t x1 = gmin(c[0] + 1, g.last(0));
  const int32_t own = g.linear(c);
  if (D == 1) {
    r.own_end = start[own + 1];
    if (x1 > c[0]) r.rest.add(start[own + 1], start[own + 2], true);
    return r;
  }
  r.own_end = start[own + (x1 - c[0]) + 1];  // own cell, then cell x + 1
  // The rows whose (z, y) offset is lexicographically positive (last axis most significant).
  for (int k = 0; k < RowRanges<D>::kMax; ++k) {
    Vec<D, int32_t> off;
    int32_t b, e;
    if (!row_at<D>(g, c, k, start, off, b, e)) continue;
    bool forward = false;
    for (int d = D - 1; d >= 1; --d)
      if (off[d] != 0) {
        forward = off[d] > 0;
        break;
      }
    if (forward) r.rest.add(b, e, off[D - 1] > 0);
  }
  return r;
}

// Calls body(i, rows) for every fluid particle of share t of `part` (thread_partition.hpp), with
// the rows of its cell: the layers of the share in particle order. Adds the time it took to the
// partition, for the next step's shares. wall_start: the boundary's cell table, or null without
// walls. `part` must have been split on this cell table.
template <int D, class Body>
inline void for_share_layers(const GridFrame<D>& g, const int32_t* start, const int32_t* wall_start,
                             ThreadPartition& part, int t, Body&& body) {
  const int64_t per_layer = g.cells_per_layer();
  const double t0 = omp_get_wtime();
  for (int layer = part.layer_begin(t); layer < part.layer_begin(t + 1); ++layer) {
    const int64_t c_end = (layer + 1) * per_layer;
    if (start[layer * per_layer] == start[c_end]) continue;  // an empty layer (the air above the water)
    for (int64_t cell = layer * per_layer; cell < c_end; ++cell) {
      const int b = start[cell], e = start[cell + 1];
      if (b == e) continue;
      const CellRows<D> rows = cell_rows<D>(g, g.unlinear(int32_t(cell)), start, wall_start);
      for (int i = b; i < e; ++i) body(i, rows);
    }
  }
  part.add_seconds(t, omp_get_wtime() - t0);
}

// Every share, one thread each.
template <int D, class Body>
inline void for_each_layer(const GridFrame<D>& g, const int32_t* start, const int32_t* wall_start,
                           ThreadPartition& part, Body&& body) {
  for_each_share(part, [&](int t) { for_share_layers<D>(g, start, wall_start, part, t, body); });
}

// The same with equal shares for `threads` threads (tests and one-off callers).
template <int D, class Body>
inline void for_each_layer(const GridFrame<D>& g, const int32_t* start, const int32_t* wall_start,
                           int threads, Body&& body) {
  ThreadPartition part(threads);
  part.split(start, g.cells_per_layer(), g.n[D - 1]);
  for_each_layer<D>(g, start, wall_start, part, body);
}

// One accumulator pair per field: own (written by the particle's own layer) and from_prev
// (written by the previous layer); see the top of this file.
template <class Real>
struct Split {
  Real* own;
  Real* from_prev;
  Real* target(bool next_layer) const { return next_layer ? from_prev : own; }
};

// Density sums, eq. (6) without the mass and the self term: afterwards own[i] + from_prev[i] is
// sum_{j != i} W(r_ij) over fluid and boundary neighbours. Both must be zero on entry.
// The position arrays' base pointers, copied out of a view into the pass' own locals. Read from
// the view inside a lane loop, GCC did not see them as invariant in 3D: it formed every lane's
// address as a 64-bit vector and gathered (12 gathers per 8-lane chunk of grid's density pass,
// most of its time), where contiguous candidates need plain vector loads.
template <class P, int D>
struct PositionArrays {
  typename P::Coord* x[D];
  int32_t* cell[D];
  template <class View>
  explicit PositionArrays(const View& v) {
    for (int d = 0; d < D; ++d) {
      x[d] = v.x[d];
      if constexpr (P::cell_relative) cell[d] = v.cell[d];
      else cell[d] = nullptr;
    }
  }
};

// K: the kernel (the paper's cubic spline, or any of core/physics/kernel_list.hpp).
// flatten (here and on force_half): every call inside, the row loops' lane lambdas and the pair
// physics, is inlined into this function, whether or not it is inlined into its caller. In 3D
// GCC left it out of line, and its chunk loops then ran scalar: flattened, dsph3d (30,000
// particles, 1 thread, Zen 3) took 1.44 s instead of 2.01 in double, 1.30 instead of 1.97 in
// single, 2.49 instead of 3.25 in grid; 2D is unchanged. Forcing the lane lambdas inline
// instead (always_inline) made 2D 1.9x slower. Bit-identical either way (no FMA contraction).
// static (here, on density_half and on force_half): flattened, they are no longer inlined into
// their callers, and as inline functions their out-of-line copies would be shared across
// translation units. The linker then took the copy of tests/backend/half_stencil_test.cpp, which
// is compiled with FMA contraction, and the test program's solver gave other bits than the
// program's (MeasuresValidation.DamBreakImpactPeakNeedsTheSensorRate saw another impact). Each
// file now keeps its own copy, compiled with its own flags.
template <class P, int D, class K>
__attribute__((flatten)) static inline void density_half_with(int i, const CellRows<D>& rows, const FluidView<P, D>& f,
                              Split<typename P::Real> sum, const BoundaryView<P, D>& b,
                              const GridFrame<D>& g, const K& kernel) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const auto pi = P::template load<D>(f.x, f.cell, i);
  const PositionArrays<P, D> fp(f), bp(b);
  const K kern = kernel;
  const Real far = Real(4) * kern.support2;
  Real mine[W] = {};
  Real lane_r2[W];  // per lane: r^2 of its candidate (for_row_chunks_near's first pass)
  auto near = [&](const auto& x, const auto& cell, int l, int j) {
    const auto rij = P::pair_vector(pi, P::template load<D>(x, cell, j), g);
    lane_r2[l] = dot(rij, rij);
    return lane_r2[l] < kern.support2;
  };
  auto fluid = [&](int jb, int je, Real* out) {
    for_row_chunks_near<W>(
        jb, je, f.n, [&](int l, int j) { return near(fp.x, fp.cell, l, j); },
        [&](int l, int j, bool valid) {
          const Real r2 = valid ? lane_r2[l] : far;
          const Real w = kern.w(r2);
          mine[l] += w;
          if (valid) out[j] += w;
        });
  };
  fluid(i + 1, rows.own_end, sum.own);
  for (int r = 0; r < rows.rest.count; ++r)
    fluid(rows.rest.begin[r], rows.rest.end[r], sum.target(rows.rest.next_layer[r]));
  for (int r = 0; r < rows.wall.count; ++r)
    for_row_chunks_near<W>(
        rows.wall.begin[r], rows.wall.end[r], b.n, [&](int l, int j) { return near(bp.x, bp.cell, l, j); },
        [&](int l, int, bool valid) {
          const Real r2 = valid ? lane_r2[l] : far;
          mine[l] += kern.w(r2);
        });
  sum.own[i] += lane_sum<W>(mine);
}

// The paper's: with the run's cubic spline.
template <class P, int D>
static inline void density_half(int i, const CellRows<D>& rows, const FluidView<P, D>& f,
                         Split<typename P::Real> sum, const BoundaryView<P, D>& b,
                         const GridFrame<D>& g, const Constants<typename P::Real, D>& k) {
  density_half_with<P, D>(i, rows, f, sum, b, g, k.kernel);
}

// Force sums, eq. (7) with (8)-(13) and the wall terms, without gravity: afterwards
// acc[d].own[i] + acc[d].from_prev[i] is the acceleration sum and max(mu.own[i],
// mu.from_prev[i]) the largest |mu_ij|. All must be zero on entry. pr and c: p / rho^2 and
// sound speed per particle.
template <class P, int D>
__attribute__((flatten)) static inline void force_half(int i, const CellRows<D>& rows, const FluidView<P, D>& f,
                       const typename P::Real* pr, const typename P::Real* c,
                       const Split<typename P::Real> (&acc)[D], Split<typename P::Real> mu,
                       const BoundaryView<P, D>& b, const GridFrame<D>& g,
                       const Constants<typename P::Real, D>& kref) {
  using Real = typename P::Real;
  constexpr int W = P::cpu_lanes;
  const Constants<Real, D> k = kref;  // a local copy: its fields are loop invariants to the vectoriser
  const auto me = ForceSubject<P, D>::load(i, f, g, k);
  const PositionArrays<P, D> fp(f), bp(b);
  const Real far = Real(4) * k.kernel.support2;
  Real mine[D][W] = {};
  Real mine_mu[W] = {};
  // for_row_chunks_near's first pass: whether a candidate is within reach (the pair loop then
  // computes its pair vector again: keeping it per lane left one instance unvectorised)
  const Real fluid_reach2 = k.kernel.support2, wall_reach2 = gmax(k.kernel.support2, k.wall.r0sq);
  auto near = [&](const auto& x, const auto& cell, int j, Real reach2) {
    const auto rij = P::pair_vector(me.pos, P::template load<D>(x, cell, j), g);
    return dot(rij, rij) < reach2;
  };
  auto fluid = [&](int jb, int je, bool next_layer) {
    Real* out[D];
    for (int d = 0; d < D; ++d) out[d] = acc[d].target(next_layer);
    Real* const out_mu = mu.target(next_layer);
    for_row_chunks_near<W>(jb, je, f.n, [&](int, int j) { return near(fp.x, fp.cell, j, fluid_reach2); },
                           [&](int l, int j, bool valid) {
      const auto rij = P::pair_vector(me.pos, P::template load<D>(fp.x, fp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Real vr = Real(0);
      for (int d = 0; d < D; ++d) vr += Real(me.v[d] - f.v[d][j]) * rij[d];
      Real s, amu;
      fluid_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, f.rho[j], pr[j], c[j], s, amu);
      for (int d = 0; d < D; ++d) mine[d][l] += s * rij[d];
      mine_mu[l] = gmax(mine_mu[l], amu);
      if (valid) {  // Newton's third law: r_ji = -r_ij, the same s and |mu|
        for (int d = 0; d < D; ++d) out[d][j] -= s * rij[d];
        out_mu[j] = gmax(out_mu[j], amu);
      }
    });
  };
  fluid(i + 1, rows.own_end, false);
  for (int r = 0; r < rows.rest.count; ++r)
    fluid(rows.rest.begin[r], rows.rest.end[r], rows.rest.next_layer[r]);
  for (int r = 0; r < rows.wall.count; ++r)
    for_row_chunks_near<W>(rows.wall.begin[r], rows.wall.end[r], b.n,
                           [&](int, int j) { return near(bp.x, bp.cell, j, wall_reach2); },
                           [&](int l, int j, bool valid) {
      const auto rij = P::pair_vector(me.pos, P::template load<D>(bp.x, bp.cell, j), g);
      const Real r2 = valid ? dot(rij, rij) : far;
      Real vr = Real(0);
      for (int d = 0; d < D; ++d) vr += Real(me.v[d]) * rij[d];
      Real s, amu;
      wall_pair<Real, D>(k, me.rho, me.pr, me.c, r2, vr, s, amu);
      for (int d = 0; d < D; ++d) mine[d][l] += s * rij[d];
      mine_mu[l] = gmax(mine_mu[l], amu);
    });
  for (int d = 0; d < D; ++d) acc[d].own[i] += lane_sum<W>(mine[d]);
  mu.own[i] = gmax(mu.own[i], lane_max<W>(mine_mu));
}

}  // namespace gridsph::cpu

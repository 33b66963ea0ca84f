// Cluster pairs against the row loops, for the density sums of eq. (6): which loop structure
// gets more of a core's SIMD units on the pairs of a 2D SPH step.
//   build-bench/bench/gridsph_microbench --benchmark_filter=Density
//
// The particles: the fluid block of `--reference dsph2d` (100 x 200 at dx = 0.01 m, h = 1.414 dx,
// jittered by up to 0.1 dx so that distances are not all equal), sorted by (cell, id) as the
// solver sorts them, without walls, in single precision, on one thread.
//  * Rows: the CPU solver's own pass (cpu::density_half: for each particle, its forward half
//    stencil as contiguous candidate rows, in SIMD chunks of 8 candidates, chunks with no
//    candidate within 2h skipped).
//  * Cluster pairs, as in GROMACS' nbnxm kernels: each cell's particles in clusters of 4
//    (the last one padded with far-away lanes), a cluster against each cluster of its forward
//    half stencil in one 16-lane evaluation (4 x 4 pairs, no per-candidate masks except the
//    cluster against itself), a bounding-box test per cluster pair first; the sums of a cluster
//    pair go to both clusters (Newton's third law) as in the row loops.
// Both are checked against each other before they are timed (every particle's sum to 1e-5).
// The cluster layout is built outside the timed loop (the sort would build it in a solver);
// BM_ClusterLayout times that build alone.
#include <benchmark/benchmark.h>
#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/constants.hpp"
#include "core/grid_frame.hpp"
#include "core/precision.hpp"
#include "cpu/cell_sort.hpp"
#include "cpu/half_stencil.hpp"

namespace gridsph {
namespace {

constexpr int D = 2;
using P = SinglePolicy;

// The dsph2d fluid block, sorted by (cell, id), with its cell table.
struct Block {
  GridFrame<D> g;
  Constants<float, D> k;
  int n = 0;
  std::vector<float> x[D];
  std::vector<int32_t> cell[D];
  std::vector<int32_t> start;  // cell table: particles of cell c are [start[c], start[c + 1])
};

Block make_block() {
  constexpr double dx = 0.01, h = 1.414 * dx;
  constexpr int nx = 100, ny = 200;
  Block b;
  b.g.origin[0] = b.g.origin[1] = -0.1;
  b.g.cell_size = 2 * h * (1 + kCellMargin);
  b.g.inv_cell_size = 1 / b.g.cell_size;
  b.g.n[0] = int(std::ceil(4.2 * b.g.inv_cell_size));
  b.g.n[1] = int(std::ceil(4.1 * b.g.inv_cell_size));
  b.k.kernel = CubicSpline<D, float>::make(h);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> jitter(-0.1 * dx, 0.1 * dx);
  std::vector<Vec<D, double>> pos(size_t(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) pos[size_t(iy) * nx + ix] = {(ix + 0.5) * dx + jitter(rng), (iy + 0.5) * dx + jitter(rng)};
  b.n = int(pos.size());
  std::vector<int32_t> key(pos.size());
  for (size_t i = 0; i < pos.size(); ++i) {
    const auto c = P::cell_of<D>(P::from_double<D>(pos[i], b.g), b.g);
    key[i] = b.g.linear(c);
  }
  // The solver's own stable counting sort by cell; ids are the generation order, so a stable
  // sort is already the (cell, id) order. It also gives the cell table.
  std::vector<int32_t> order;
  CellSorter().sort(key.data(), b.n, int(b.g.cell_count()), 1, b.start, order);
  for (int d = 0; d < D; ++d) {
    b.x[d].resize(pos.size());
    b.cell[d].resize(pos.size());
  }
  for (size_t k = 0; k < order.size(); ++k) {
    const auto p = P::from_double<D>(pos[size_t(order[k])], b.g);
    const auto c = P::cell_of<D>(p, b.g);
    for (int d = 0; d < D; ++d) {
      b.x[d][k] = p.x[d];
      b.cell[d][k] = c[d];
    }
  }
  return b;
}

// The row loops: the solver's density pass over every particle, into own + from_prev.
void density_rows(const Block& b, std::vector<float>& own, std::vector<float>& prev) {
  FluidView<P, D> f;
  f.n = b.n;
  for (int d = 0; d < D; ++d) {
    f.x[d] = const_cast<float*>(b.x[d].data());
    f.cell[d] = const_cast<int32_t*>(b.cell[d].data());
  }
  BoundaryView<P, D> none;
  std::fill(own.begin(), own.end(), 0.0f);
  std::fill(prev.begin(), prev.end(), 0.0f);
  const cpu::Split<float> sum{own.data(), prev.data()};
  for (int64_t c = 0; c < b.g.cell_count(); ++c) {
    const int s = b.start[size_t(c)], e = b.start[size_t(c) + 1];
    if (s == e) continue;
    const auto rows = cpu::cell_rows<D>(b.g, b.g.unlinear(int32_t(c)), b.start.data(), nullptr);
    for (int i = s; i < e; ++i) cpu::density_half<P, D>(i, rows, f, sum, none, b.g, b.k);
  }
}

// Each cell's particles in clusters of 4 lanes; padding lanes far away (outside every support).
struct Clusters {
  static constexpr int L = 4;
  std::vector<float> x[D];           // cluster k's lanes are [L k, L k + L)
  std::vector<int32_t> particle;     // the particle of each lane, -1 for padding
  std::vector<float> lo[D], hi[D];   // bounding box of each cluster's particles
  std::vector<int32_t> first;        // clusters of cell c are [first[c], first[c + 1])
};

void build_clusters(const Block& b, Clusters& cl) {
  const int64_t cells = b.g.cell_count();
  cl.first.assign(size_t(cells) + 1, 0);
  for (int64_t c = 0; c < cells; ++c)
    cl.first[size_t(c) + 1] = cl.first[size_t(c)] + (b.start[size_t(c) + 1] - b.start[size_t(c)] + Clusters::L - 1) / Clusters::L;
  const size_t ncl = size_t(cl.first.back());
  for (int d = 0; d < D; ++d) {
    cl.x[d].assign(ncl * Clusters::L, 1e6f);
    cl.lo[d].assign(ncl, 1e30f);
    cl.hi[d].assign(ncl, -1e30f);
  }
  cl.particle.assign(ncl * Clusters::L, -1);
  for (int64_t c = 0; c < cells; ++c)
    for (int i = b.start[size_t(c)]; i < b.start[size_t(c) + 1]; ++i) {
      const int lane = cl.first[size_t(c)] * Clusters::L + (i - b.start[size_t(c)]);
      const int k = lane / Clusters::L;
      cl.particle[size_t(lane)] = i;
      for (int d = 0; d < D; ++d) {
        cl.x[d][size_t(lane)] = b.x[d][size_t(i)];
        cl.lo[d][size_t(k)] = std::min(cl.lo[d][size_t(k)], b.x[d][size_t(i)]);
        cl.hi[d][size_t(k)] = std::max(cl.hi[d][size_t(k)], b.x[d][size_t(i)]);
      }
    }
}

// The cluster-pair pass: sums per lane (the particle's sum for real lanes).
int64_t density_clusters(const Block& b, const Clusters& cl, std::vector<float>& sum) {
  int64_t blocks = 0;  // cluster pairs evaluated
  constexpr int L = Clusters::L, LL = L * L;
  const auto kern = b.k.kernel;
  const float* const cx = cl.x[0].data();
  const float* const cy = cl.x[1].data();
  float* const out = sum.data();
  std::fill(sum.begin(), sum.end(), 0.0f);
  // Self-pairs of a cluster against itself: only lanes (a, c) with c > a.
  float self_mask[LL], one_mask[LL];
  for (int l = 0; l < LL; ++l) {
    self_mask[l] = (l % L) > (l / L) ? 1.0f : 0.0f;
    one_mask[l] = 1.0f;
  }
  const int nx = b.g.n[0], ny = b.g.n[1];
  for (int cyi = 0; cyi < ny; ++cyi)
    for (int cxi = 0; cxi < nx; ++cxi) {
      const int cell = cyi * nx + cxi;
      const int k_end = cl.first[size_t(cell) + 1];
      // The forward half stencil in clusters: the rest of this cell and cell x + 1, then the
      // three cells of the row above (contiguous cluster ranges, as the particle rows are).
      const int own_end = cl.first[size_t(cyi * nx + std::min(cxi + 1, nx - 1)) + 1];
      int up_b = 0, up_e = 0;
      if (cyi + 1 < ny) {
        up_b = cl.first[size_t((cyi + 1) * nx + std::max(cxi - 1, 0))];
        up_e = cl.first[size_t((cyi + 1) * nx + std::min(cxi + 1, nx - 1)) + 1];
      }
      for (int I = cl.first[size_t(cell)]; I < k_end; ++I) {
        float xi[LL], yi[LL], acc[LL] = {};
        for (int l = 0; l < LL; ++l) {
          xi[l] = cx[I * L + l / L];
          yi[l] = cy[I * L + l / L];
        }
        auto pair_block = [&](int J, bool self) {
          alignas(64) float xj[LL], yj[LL], w[LL];
#ifdef __AVX512F__
          _mm512_store_ps(xj, _mm512_broadcast_f32x4(_mm_loadu_ps(cx + J * L)));
          _mm512_store_ps(yj, _mm512_broadcast_f32x4(_mm_loadu_ps(cy + J * L)));
#else
          for (int l = 0; l < LL; ++l) {
            xj[l] = cx[J * L + l % L];
            yj[l] = cy[J * L + l % L];
          }
#endif
          const float* const m = self ? self_mask : one_mask;
#pragma omp simd aligned(xj, yj, w : 64)
          for (int l = 0; l < LL; ++l) {
            const float dx = xi[l] - xj[l];
            const float dy = yi[l] - yj[l];
            w[l] = kern.w(dx * dx + dy * dy) * m[l];
            acc[l] += w[l];
          }
          ++blocks;
#pragma omp simd
          for (int c = 0; c < L; ++c) out[J * L + c] += (w[c] + w[L + c]) + (w[2 * L + c] + w[3 * L + c]);
        };
        auto near_box = [&](int J) {
          float d2 = 0;
          for (int d = 0; d < D; ++d) {
            const float gap = std::max({0.0f, cl.lo[d][size_t(J)] - cl.hi[d][size_t(I)], cl.lo[d][size_t(I)] - cl.hi[d][size_t(J)]});
            d2 += gap * gap;
          }
          return d2 < kern.support2;
        };
        pair_block(I, true);
        for (int J = I + 1; J < own_end; ++J)
          if (near_box(J)) pair_block(J, false);
        for (int J = up_b; J < up_e; ++J)
          if (near_box(J)) pair_block(J, false);
        for (int a = 0; a < L; ++a) {
          float s = 0;
          for (int c = 0; c < L; ++c) s += acc[a * L + c];
          out[I * L + a] += s;
        }
      }
    }
  return blocks;
}

struct Fixture {
  Block b = make_block();
  Clusters cl;
  std::vector<float> own, prev, lanes;
  double pairs_per_particle = 0;
  Fixture() {
    own.resize(size_t(b.n));
    prev.resize(size_t(b.n));
    build_clusters(b, cl);
    lanes.resize(cl.particle.size());
    // The two loops must agree before either is timed.
    density_rows(b, own, prev);
    density_clusters(b, cl, lanes);
    int bad = 0;
    for (size_t lane = 0; lane < cl.particle.size(); ++lane) {
      const int i = cl.particle[lane];
      if (i < 0) continue;
      const double ref = double(own[size_t(i)]) + double(prev[size_t(i)]);
      if (std::abs(double(lanes[lane]) - ref) > 1e-5 * std::abs(ref) + 1e-3) ++bad;
    }
    // Pairs within 2h per particle (each counted once, as both loops evaluate it once).
    const auto kern = b.k.kernel;
    int64_t near = 0;
    for (int i = 0; i < b.n; ++i)
      for (int j = i + 1; j < b.n; ++j) {
        const float dx = b.x[0][size_t(i)] - b.x[0][size_t(j)], dy = b.x[1][size_t(i)] - b.x[1][size_t(j)];
        if (dx * dx + dy * dy < kern.support2) ++near;
      }
    pairs_per_particle = double(near) / b.n;
    if (bad) throw std::runtime_error("cluster-pair and row-loop density sums differ for " + std::to_string(bad) + " particles");
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_DensityRows(benchmark::State& st) {
  auto& fx = fixture();
  for (auto _ : st) {
    density_rows(fx.b, fx.own, fx.prev);
    benchmark::DoNotOptimize(fx.own.data());
  }
  st.counters["pairs_within_2h_per_particle"] = fx.pairs_per_particle;
  st.SetItemsProcessed(int64_t(st.iterations()) * fx.b.n);
}

void BM_DensityClusterPairs(benchmark::State& st) {
  auto& fx = fixture();
  int64_t blocks = 0;
  for (auto _ : st) {
    blocks = density_clusters(fx.b, fx.cl, fx.lanes);
    benchmark::DoNotOptimize(fx.lanes.data());
  }
  st.counters["lanes_per_particle"] = double(blocks) * Clusters::L * Clusters::L / double(fx.b.n);
  st.counters["clusters"] = double(fx.cl.first.back());
  st.counters["lane_fill"] = double(fx.b.n) / double(fx.cl.particle.size());
  st.SetItemsProcessed(int64_t(st.iterations()) * fx.b.n);
}

void BM_ClusterLayout(benchmark::State& st) {
  auto& fx = fixture();
  Clusters cl;
  for (auto _ : st) {
    build_clusters(fx.b, cl);
    benchmark::DoNotOptimize(cl.x[0].data());
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * fx.b.n);
}

BENCHMARK(BM_DensityRows)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DensityClusterPairs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClusterLayout)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gridsph

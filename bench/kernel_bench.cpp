// Micro-benchmarks (Google Benchmark): the cubic spline W and its gradient factor in float and
// double, the pair vector r_i - r_j of each precision policy, and a solver step (search, density,
// forces, integrate) per policy on a small 2D lattice through the public Solver interface, with
// the per-phase seconds per step as counters.
//   build-bench/bench/gridsph_microbench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "case/particle_builder.hpp"
#include "core/kernel.hpp"
#include "core/precision.hpp"
#include "run/bench_runner.hpp"
#include "model/solver.hpp"
#include "run/make_solver.hpp"

namespace gridsph {
namespace {

constexpr int kPairs = 4096;
constexpr double kH = 0.0023;  // h of the built-in case

template <class T>
std::vector<T> squared_distances() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 2.2 * kH);  // ~90 % inside the support
  std::vector<T> r2(kPairs);
  for (auto& v : r2) {
    const double r = u(rng);
    v = T(r * r);
  }
  return r2;
}

template <class T>
void BM_KernelW(benchmark::State& st) {
  const auto k = CubicSpline<2, T>::make(kH);
  const auto r2 = squared_distances<T>();
  for (auto _ : st) {
    T s = T(0);
    for (int i = 0; i < kPairs; ++i) s += k.w(r2[i]);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * kPairs);
}

template <class T>
void BM_KernelGrad(benchmark::State& st) {
  const auto k = CubicSpline<2, T>::make(kH);
  const auto r2 = squared_distances<T>();
  for (auto _ : st) {
    T s = T(0);
    for (int i = 0; i < kPairs; ++i) s += k.grad_factor(r2[i]);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * kPairs);
}

BENCHMARK(BM_KernelW<float>);
BENCHMARK(BM_KernelW<double>);
BENCHMARK(BM_KernelGrad<float>);
BENCHMARK(BM_KernelGrad<double>);

// Pair vectors between neighbouring particles of a jittered 2D lattice far from the origin (at
// 1000 m, where absolute float coordinates lose the digits the grid modes keep).
template <class P>
void BM_PairVector(benchmark::State& st) {
  constexpr int D = 2;
  GridFrame<D> g;
  g.origin[0] = g.origin[1] = 1000.0;
  g.cell_size = 2 * kH * (1 + kCellMargin);
  g.inv_cell_size = 1.0 / g.cell_size;
  g.n[0] = g.n[1] = 1024;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const double dx = kH / 1.3;
  std::vector<typename P::template Pos<D>> pos(kPairs + 1);
  for (int i = 0; i <= kPairs; ++i) {
    Vec<D, double> x;
    x[0] = 1000.0 + (double(i % 64) + 0.5 + u(rng)) * dx;
    x[1] = 1000.0 + (double(i / 64) + 0.5 + u(rng)) * dx;
    pos[i] = P::template from_double<D>(x, g);
  }
  for (auto _ : st) {
    typename P::Real s = 0;
    for (int i = 0; i < kPairs; ++i) {
      const auto r = P::pair_vector(pos[i], pos[i + 1], g);
      s += r[0] * r[0] + r[1] * r[1];
    }
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(int64_t(st.iterations()) * kPairs);
}

BENCHMARK(BM_PairVector<DoublePolicy>);
BENCHMARK(BM_PairVector<SinglePolicy>);
BENCHMARK(BM_PairVector<GridPolicy>);
BENCHMARK(BM_PairVector<GridFloatPolicy>);

// One solver step on the built-in 2D dam break scaled to about 3000 particles, one thread.
// Counters: seconds per step of each phase (from Solver::times()) and particle steps per second.
void BM_SolverStep(benchmark::State& st, const char* precision) {
  const CaseConfig cfg =
      scale_case_to_particles(case_text_loader(default_case_toml(), "<builtin dam_break_2d>", {"run.threads=1"}), 3000)
          .cfg;
  const SolverSetup setup = build_setup(cfg);
  auto solver = make_solver(setup, "cpu", precision);
  double dt = 0;
  for (int i = 0; i < 5; ++i) {
    dt = solver->begin_step(dt);
    solver->end_step(dt);
  }
  solver->reset_times();
  for (auto _ : st) {
    dt = solver->begin_step(dt);
    solver->end_step(dt);
  }
  const PhaseTimes t = solver->times();
  const double n = double(st.iterations());
  const double np = double(solver->n_fluid() + solver->n_boundary());
  st.counters["search_s"] = t.search / n;
  st.counters["density_s"] = t.density / n;
  st.counters["forces_s"] = t.forces / n;
  st.counters["integrate_s"] = t.integrate / n;
  st.counters["particles"] = np;
  st.SetItemsProcessed(int64_t(n * np));
}

BENCHMARK_CAPTURE(BM_SolverStep, double, "double")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SolverStep, single, "single")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SolverStep, grid, "grid")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_SolverStep, gridf, "gridf")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gridsph

// The CUDA backend against the CPU backend (its reference): same initial state, the same run to
// round-off, bit-identical repeats and resumes, the same failure messages. Parameterised by mode
// and dimension over the CUDA backend of this test program: the real device where one is present
// (gridsph_tests), the emulated device otherwise (gridsph_tests_emu, in every build and CI run).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cuda/cuda_solver.hpp"
#include "support/backends.hpp"
#include "support/short_runs.hpp"
#include "support/source_files.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

constexpr double kDt = 1e-4;  // below courant h / c0 (1.2e-4 in 2D, 1.7e-4 in 3D) for both cases
constexpr int kSteps = 200;

// 2D: the small dam break of short_runs.hpp (a / 12: 288 fluid particles).
// 3D: cases/dam_break_3d.toml at dx = a / 8 (1024 fluid particles), its domain widened for the
// three wall layers of 7 mm.
SolverSetup small_case(int dim) {
  SolverSetup s = dim == 2 ? build_setup(read_case_string(small_dam_break_toml(12), "<test>"))
                           : build_setup(read_case_file(source_file("cases/dam_break_3d.toml"),
                                                        {"resolution.dx=0.00714375", "domain.min=[-0.03, -0.03, -0.03]",
                                                         "domain.max=[0.2586, 0.08715, 0.5715]"}));
  s.threads = 1;
  return s;
}

std::unique_ptr<Solver> run_solver(const SolverSetup& s, const std::string& backend, const std::string& prec,
                                   int steps, double dt_fixed, double* last_dt_stable = nullptr) {
  auto solver = make_solver(s, backend, prec);
  double dt_prev = 0;
  for (int k = 0; k < steps; ++k) {
    const double dt_stable = solver->begin_step(dt_prev);
    if (last_dt_stable) *last_dt_stable = dt_stable;
    solver->end_step(dt_fixed);
    dt_prev = dt_fixed;
  }
  return solver;
}

Snapshot snap_of(const Solver& s) {
  Snapshot out;
  s.snapshot(out);
  return out;
}

std::string state_of(const Solver& s) {
  std::ostringstream o;
  s.save_state(o);
  return o.str();
}

// Every fluid particle is still there, finite and inside the case's domain.
void expect_no_particle_lost(const SolverSetup& s, const Snapshot& snap, const std::string& what) {
  ASSERT_EQ(snap.n_fluid, s.n_fluid()) << what;
  int bad = 0;
  for (size_t i = 0; i < snap.n_fluid; ++i)
    for (int d = 0; d < s.dim; ++d) {
      const double x = snap.pos[3 * i + d];
      const double lo = s.grid_origin[d], hi = lo + s.ncell[d] * s.cell_size;
      if (!std::isfinite(x) || x < lo || x >= hi) ++bad;
    }
  EXPECT_EQ(bad, 0) << what;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

class CudaBackend : public ::testing::TestWithParam<Combo> {};

}  // namespace

TEST_P(CudaBackend, InitialStateIsTheCpuState) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  auto cpu = make_solver(s, "cpu", c.mode);
  auto gpu = make_solver(s, "cuda", c.mode);
  EXPECT_EQ(gpu->backend(), "cuda");
  EXPECT_EQ(gpu->precision(), c.mode);
  EXPECT_EQ(gpu->dim(), c.dim);
  EXPECT_EQ(gpu->n_fluid(), cpu->n_fluid());
  EXPECT_EQ(gpu->n_boundary(), cpu->n_boundary());
  // Same conversion, same boundary sort: the checkpoints are the same bytes.
  EXPECT_TRUE(state_of(*cpu) == state_of(*gpu)) << describe(c);
  const Snapshot a = snap_of(*cpu), b = snap_of(*gpu);
  EXPECT_EQ(a.pos, b.pos) << describe(c);
  EXPECT_EQ(a.id, b.id) << describe(c);
  EXPECT_EQ(a.type, b.type) << describe(c);
}

// The two backends run the same per-pair functions on the same particle order (both sorts give
// the unique stable order), but sum them differently: the GPU gathers every neighbour of a
// particle in cell order, the CPU evaluates each pair once and adds it to both particles
// (half_stencil.hpp); on a real GPU nvcc also contracts a*b+c into FMAs where g++ chooses
// differently. That is ~1 ulp per sum, amplified by the stiff Tait EOS (relative density errors
// grow ~7 / (x^7 - 1), a few hundred near rho0) and carried for 200 steps, during which the column
// has barely started to fall (0.02 s, g t^2 / 2 = 2 mm ~ 0.4 dx). Expected differences are
// ~1e-13 dx in double and ~1e-5 dx with float storage or arithmetic; the tolerances leave two
// orders of magnitude above that:
//   double: RMS / dx < 1e-9;  single, grid, gridf: RMS / dx < 1e-3.
TEST_P(CudaBackend, MatchesCpuAfter200Steps) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  double dt_cpu = 0, dt_gpu = 0;
  const Snapshot a = snap_of(*run_solver(s, "cpu", c.mode, kSteps, kDt, &dt_cpu));
  const Snapshot b = snap_of(*run_solver(s, "cuda", c.mode, kSteps, kDt, &dt_gpu));
  expect_no_particle_lost(s, a, describe(c) + " cpu");
  expect_no_particle_lost(s, b, describe(c) + " cuda");
  const double rms = rms_position_difference(a, b) / s.physics.dx;
  const double tol = c.mode == "double" ? 1e-9 : 1e-3;
  EXPECT_LT(rms, tol) << describe(c);
  // The stable dt is a minimum over the same values up to the same round-off.
  EXPECT_NEAR(dt_gpu, dt_cpu, tol * dt_cpu) << describe(c);
  // It moved: gravity pulled the column down by about g t^2 / 2.
  double max_v = 0;
  for (size_t i = 0; i < b.n_fluid; ++i) max_v = std::max(max_v, std::abs(b.vel[3 * i + c.dim - 1]));
  EXPECT_GT(max_v, 0.01) << describe(c);
  const double dv = max_abs_difference(a.vel, b.vel), drho = max_abs_difference(a.rho, b.rho);
  std::printf("  %s on %s: rms(cuda - cpu) / dx = %.3e (tolerance %.0e), max |dv| = %.3e m/s, max |drho| = %.3e\n",
              describe(c).c_str(), cuda_device_name().c_str(), rms, tol, dv, drho);
  RecordProperty("rms_over_dx", std::to_string(rms));
}

TEST_P(CudaBackend, RepeatedRunIsBitIdentical) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  auto r1 = run_solver(s, "cuda", c.mode, kSteps, kDt);
  auto r2 = run_solver(s, "cuda", c.mode, kSteps, kDt);
  const Snapshot a = snap_of(*r1), b = snap_of(*r2);
  EXPECT_EQ(a.pos, b.pos) << describe(c);
  EXPECT_EQ(a.vel, b.vel) << describe(c);
  EXPECT_EQ(a.rho, b.rho) << describe(c);
  EXPECT_EQ(a.p, b.p) << describe(c);
  EXPECT_TRUE(state_of(*r1) == state_of(*r2)) << describe(c);
}

TEST_P(CudaBackend, ResumeFromCheckpointIsBitIdentical) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  auto straight = run_solver(s, "cuda", c.mode, 50, kDt);
  const std::string saved = state_of(*straight);
  for (int k = 0; k < 50; ++k) {
    straight->begin_step(kDt);
    straight->end_step(kDt);
  }
  auto resumed = make_solver(s, "cuda", c.mode);
  std::istringstream in(saved);
  resumed->load_state(in);
  EXPECT_TRUE(state_of(*resumed) == saved) << describe(c);
  for (int k = 0; k < 50; ++k) {
    resumed->begin_step(kDt);
    resumed->end_step(kDt);
  }
  const Snapshot a = snap_of(*straight), b = snap_of(*resumed);
  EXPECT_EQ(a.pos, b.pos) << describe(c);
  EXPECT_EQ(a.vel, b.vel) << describe(c);
  EXPECT_TRUE(state_of(*straight) == state_of(*resumed)) << describe(c);
}

// A CPU checkpoint resumes on the GPU and a GPU one on the CPU: the format is the field list's
// for both.
TEST_P(CudaBackend, CheckpointsMoveBetweenBackends) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  auto cpu = run_solver(s, "cpu", c.mode, 20, kDt);
  const std::string saved = state_of(*cpu);
  auto gpu = make_solver(s, "cuda", c.mode);
  std::istringstream in(saved);
  gpu->load_state(in);
  EXPECT_TRUE(state_of(*gpu) == saved) << describe(c);
  const Snapshot a = snap_of(*cpu), b = snap_of(*gpu);
  EXPECT_EQ(a.pos, b.pos) << describe(c);
  EXPECT_EQ(a.vel, b.vel) << describe(c);
  EXPECT_EQ(a.rho, b.rho) << describe(c);
  gpu->begin_step(kDt);
  gpu->end_step(kDt);
  expect_no_particle_lost(s, snap_of(*gpu), describe(c));
  // and back
  const std::string from_gpu = state_of(*gpu);
  auto cpu2 = make_solver(s, "cpu", c.mode);
  std::istringstream in2(from_gpu);
  cpu2->load_state(in2);
  EXPECT_TRUE(state_of(*cpu2) == from_gpu) << describe(c);
}

// A particle that leaves the domain is removed and reported with its state, identically (ids,
// reasons) on both backends, and the run goes on with the rest.
TEST_P(CudaBackend, ParticleLeavingTheDomainIsRemovedLikeOnCpu) {
  const Combo c = GetParam();
  SolverSetup s = small_case(c.dim);
  s.fluid_vel.assign(s.fluid_pos.size(), 0.0);
  s.fluid_vel[0] = -1000.0;  // particle 0 crosses the lower x face (0.02 m away) in one step
  s.fluid_vel[size_t(5 * c.dim)] = -1000.0;  // and particle 5
  std::vector<LostParticle> lost[2], all_lost[2];  // at the first step; over all six
  Snapshot after[2];
  int k = 0;
  for (const char* backend : {"cpu", "cuda"}) {
    auto solver = make_solver(s, backend, c.mode);
    solver->begin_step(0);
    EXPECT_TRUE(solver->take_lost().empty()) << backend;
    solver->end_step(kDt);
    solver->begin_step(kDt);
    lost[k] = all_lost[k] = solver->take_lost();
    EXPECT_EQ(solver->n_fluid(), s.n_fluid() - lost[k].size()) << backend << " " << describe(c);
    for (int step = 0; step < 5; ++step) {  // the two fast particles' neighbours may follow them out
      solver->end_step(kDt);
      solver->begin_step(kDt);
      for (const LostParticle& p : solver->take_lost()) all_lost[k].push_back(p);
    }
    after[k] = snap_of(*solver);
    EXPECT_EQ(after[k].n_fluid, s.n_fluid() - all_lost[k].size()) << backend << " " << describe(c);
    ++k;
  }
  // Particle 0 left (first in id order); whatever else the two 1000 m/s particles did to their
  // neighbours (the viscous and wall forces of such a pair are huge), it is the same on both
  // backends, up to rounding: the two round the pair sums differently, and on a real GPU nvcc
  // contracts into FMAs where the CPU's passes do not, so a neighbour that ends this step within
  // rounding of a domain face or a density limit may be removed by one backend and not the other.
  // Such a flip is allowed, and only such: every id in one list and not the other must lie within
  // the run's rounding band (that of MatchesCpuAfter200Steps) of the threshold it crossed.
  ASSERT_GE(lost[0].size(), 1u) << describe(c);
  ASSERT_GE(lost[1].size(), 1u) << describe(c);
  for (int b = 0; b < 2; ++b) {
    EXPECT_EQ(lost[b][0].id, 0u);
    EXPECT_EQ(lost[b][0].reason, LostParticle::kLeftDomain);
    EXPECT_LT(lost[b][0].pos[0], s.grid_origin[0]);
    EXPECT_NEAR(lost[b][0].vel[0], -1000.0, 1e-3);
  }
  const double band = (c.mode == "double" ? 1e-9 : 1e-3);  // relative to dx, and to rho_max
  for (int b = 0; b < 2; ++b)
    for (const LostParticle& p : all_lost[b]) {
      const LostParticle* q = nullptr;
      for (const LostParticle& o : all_lost[1 - b])
        if (o.id == p.id) q = &o;
      if (q) {
        EXPECT_EQ(p.reason, q->reason) << describe(c) << ": particle " << p.id;
        continue;
      }
      double margin = 0;  // how far past its threshold p was when it was removed
      if (p.reason == LostParticle::kLeftDomain) {
        for (int d = 0; d < s.dim; ++d) {  // the largest overshoot of a face of the domain
          const double lo = s.grid_origin[d], hi = lo + s.ncell[d] * s.cell_size;
          margin = std::max({margin, lo - p.pos[d], p.pos[d] - hi});
        }
        margin /= s.physics.dx;
      } else {
        margin = std::min(std::abs(p.rho - s.physics.rho_max), std::abs(p.rho - s.physics.rho_min)) / s.physics.rho_max;
      }
      EXPECT_LT(margin, band) << describe(c) << ": particle " << p.id << " removed only by "
                              << (b == 0 ? "cpu" : "cuda") << " (" << lost_reason_text(p.reason)
                              << "), not within rounding of the threshold";
    }
  // The drift x + dt v is the same arithmetic on both, up to contraction into an FMA (the CPU's
  // passes are compiled without it, the device contracts): within an ulp or two of x.
  EXPECT_NEAR(lost[0][0].pos[0], lost[1][0].pos[0], 4 * std::numeric_limits<float>::epsilon() * std::abs(lost[0][0].pos[0]))
      << "the drift is the same arithmetic on both";
  // The particles both still hold (all of them, unless a flip above) went on alike.
  std::map<uint32_t, size_t> at_cpu;
  for (size_t i = 0; i < after[0].n_fluid; ++i) at_cpu[after[0].id[i]] = i;
  double sum = 0;
  size_t common = 0;
  for (size_t i = 0; i < after[1].n_fluid; ++i) {
    const auto it = at_cpu.find(after[1].id[i]);
    if (it == at_cpu.end()) continue;
    ++common;
    for (int d = 0; d < 3; ++d) {
      const double e = after[0].pos[3 * it->second + d] - after[1].pos[3 * i + d];
      sum += e * e;
    }
  }
  ASSERT_GT(common, 0u) << describe(c);
  EXPECT_LT(std::sqrt(sum / double(common)) / s.physics.dx, band) << describe(c);
}

TEST_P(CudaBackend, ReportsPhaseTimesAndStorage) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  auto gpu = run_solver(s, "cuda", c.mode, 10, kDt);
  const PhaseTimes t = gpu->times();
  EXPECT_GT(t.search, 0);
  EXPECT_GT(t.density, 0);
  EXPECT_GT(t.forces, 0);
  EXPECT_GT(t.integrate, 0);
  gpu->reset_times();
  EXPECT_EQ(gpu->times().total(), 0);
  // Storage: the field list's arrays on the device plus the sort's and the reorder's scratch; a
  // sanity bound against the CPU's figure (which counts its own scratch), not an exact count.
  auto cpu = make_solver(s, "cpu", c.mode);
  EXPECT_GT(gpu->bytes_per_particle(), cpu->bytes_per_particle() * 0.5);
  EXPECT_LT(gpu->bytes_per_particle(), cpu->bytes_per_particle() * 2.0);
}

INSTANTIATE_TEST_SUITE_P(Device, CudaBackend, ::testing::ValuesIn(cuda_combos(all_modes(), {2, 3})), combo_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CudaBackend);

// The kernels promise results that do not depend on the order in which blocks and threads run
// (every thread writes only its own particle; the only atomics are a max and a count). The
// emulated device visits blocks and threads in an order drawn from a seed: two seeds, the same
// bits. (Only the emulated device lets a test choose the order; on a real device
// RepeatedRunIsBitIdentical covers the hardware's.)
class CudaBlockOrder : public ::testing::TestWithParam<Combo> {};
TEST_P(CudaBlockOrder, ResultDoesNotDependOnIt) {
  const Combo c = GetParam();
  const SolverSetup s = small_case(c.dim);
  set_device_seed(1);
  auto r1 = run_solver(s, "cuda", c.mode, 50, kDt);
  set_device_seed(0x9e3779b97f4a7c15ull);
  auto r2 = run_solver(s, "cuda", c.mode, 50, kDt);
  set_device_seed(1);
  EXPECT_TRUE(state_of(*r1) == state_of(*r2)) << describe(c);
  EXPECT_EQ(snap_of(*r1).pos, snap_of(*r2).pos) << describe(c);
}
std::vector<Combo> emulated_combos() { return set_device_seed ? cuda_combos(all_modes(), {2, 3}) : std::vector<Combo>{}; }
INSTANTIATE_TEST_SUITE_P(Emulated, CudaBlockOrder, ::testing::ValuesIn(emulated_combos()), combo_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CudaBlockOrder);

// Where this program has no CUDA backend to test (no device, or no CUDA in the build),
// `--backend cuda` must fail with a message that names the reason, for every mode, and a wrong
// mode name must still be reported as such.
class CudaUnavailable : public ::testing::TestWithParam<std::string> {};
TEST_P(CudaUnavailable, MakeSolverThrowsClearly) {
  std::string why;
  ASSERT_FALSE(cuda_device_available(&why));
  EXPECT_FALSE(why.empty());
  const SolverSetup s = small_case(2);
  try {
    make_solver(s, "cuda", GetParam());
    ADD_FAILURE() << "make_solver(cuda) returned without a device";
  } catch (const BackendUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_solver(s, "cuda", "quad"), std::invalid_argument);
}
std::vector<std::string> modes_without_cuda() {
  for (const auto& b : test_backends())
    if (b == "cuda") return {};
  return cuda_device_available() ? std::vector<std::string>{} : all_modes();
}
INSTANTIATE_TEST_SUITE_P(NoDevice, CudaUnavailable, ::testing::ValuesIn(modes_without_cuda()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CudaUnavailable);

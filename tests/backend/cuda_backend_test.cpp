// The CUDA backend against the CPU backend (its reference): same initial state, the same run to
// round-off, bit-identical repeats and resumes, the same failure messages. Every test that needs
// a device skips with "no CUDA device: <reason>" where there is none; the one that checks the
// error for a missing device runs only there.


#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cuda/cuda_solver.hpp"
#include "support/short_runs.hpp"

using namespace gridsph;
using namespace gridsph::testing;

namespace {

#define GRIDSPH_REQUIRE_CUDA()                                           \
  do {                                                                   \
    std::string why_;                                                    \
    if (!cuda_device_available(&why_)) GTEST_SKIP() << "no CUDA device: " << why_; \
  } while (0)

const char* const kModes[] = {"double", "single", "grid", "gridf"};
const int kDims[] = {2, 3};
constexpr double kDt = 1e-4;  // below courant h / c0 (1.2e-4 in 2D, 1.7e-4 in 3D) for both cases
constexpr int kSteps = 200;

// 2D: the small dam break of short_runs.hpp (a / 12: 288 fluid particles).
// 3D: cases/dam_break_3d.toml at dx = a / 8 (1024 fluid particles).
SolverSetup small_case(int dim) {
  if (dim == 2) return build_setup(read_case_string(small_dam_break_toml(12), "<test>"));
  return build_setup(read_case_file(std::string(GRIDSPH_SOURCE_DIR) + "/cases/dam_break_3d.toml",
                                    {"resolution.dx=0.00714375"}));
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

}  // namespace

TEST(CudaBackend, UnavailableWithoutDeviceThrowsClearly) {
  std::string why;
  if (cuda_device_available(&why)) GTEST_SKIP() << "a CUDA device is present; this test is for machines without";
  EXPECT_FALSE(why.empty());
  const SolverSetup s = small_case(2);
  for (const char* prec : kModes) {
    try {
      make_solver(s, "cuda", prec);
      ADD_FAILURE() << "make_solver(cuda) returned without a device";
    } catch (const BackendUnavailable& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("CUDA device"), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
    }
  }
  // A wrong precision name is reported as such, device or not.
  EXPECT_THROW(make_solver(s, "cuda", "quad"), std::invalid_argument);
}

TEST(CudaBackend, InitialStateIsTheCpuState) {
  GRIDSPH_REQUIRE_CUDA();
  for (int dim : kDims) {
    const SolverSetup s = small_case(dim);
    for (const char* prec : kModes) {
      auto cpu = make_solver(s, "cpu", prec);
      auto gpu = make_solver(s, "cuda", prec);
      EXPECT_EQ(gpu->backend(), "cuda");
      EXPECT_EQ(gpu->precision(), prec);
      EXPECT_EQ(gpu->dim(), dim);
      EXPECT_EQ(gpu->n_fluid(), cpu->n_fluid());
      EXPECT_EQ(gpu->n_boundary(), cpu->n_boundary());
      // Same conversion, same boundary sort: the checkpoints are the same bytes.
      EXPECT_TRUE(state_of(*cpu) == state_of(*gpu)) << prec << " " << dim << "D";
      const Snapshot a = snap_of(*cpu), b = snap_of(*gpu);
      EXPECT_EQ(a.pos, b.pos) << prec << " " << dim << "D";
      EXPECT_EQ(a.id, b.id) << prec << " " << dim << "D";
      EXPECT_EQ(a.type, b.type) << prec << " " << dim << "D";
    }
  }
}

// The two backends run the same per-particle code on the same particle order (the sorts are both
// the unique stable order, the gathers sum neighbours in the same order), so they differ only in
// rounding of single operations: nvcc contracts a*b+c into FMAs in the device code where g++
// (-march=native, fp-contract=fast) chooses differently on the host. That is ~1 ulp per
// operation, amplified by the stiff Tait EOS (relative density errors grow ~7 / (x^7 - 1), a few
// hundred near rho0) and carried for 200 steps, during which the column has barely started to fall
// (0.02 s, g t^2 / 2 = 2 mm ~ 0.4 dx). Expected differences are ~1e-13 dx in double and ~1e-5 dx
// with float storage or arithmetic (unit round-off 6e-8 of a position ~ 20 dx, times the same
// amplification); the tolerances leave about two orders of magnitude above that:
//   double: RMS / dx < 1e-9;  single, grid, gridf: RMS / dx < 1e-3.
TEST(CudaBackend, MatchesCpuAfter200Steps) {
  GRIDSPH_REQUIRE_CUDA();
  for (int dim : kDims) {
    const SolverSetup s = small_case(dim);
    for (const char* prec : kModes) {
      const std::string what = std::string(prec) + " " + std::to_string(dim) + "D";
      double dt_cpu = 0, dt_gpu = 0;
      const Snapshot a = snap_of(*run_solver(s, "cpu", prec, kSteps, kDt, &dt_cpu));
      const Snapshot b = snap_of(*run_solver(s, "cuda", prec, kSteps, kDt, &dt_gpu));
      expect_no_particle_lost(s, a, what + " cpu");
      expect_no_particle_lost(s, b, what + " cuda");
      const double rms = rms_position_difference(a, b) / s.physics.dx;
      const double tol = std::string(prec) == "double" ? 1e-9 : 1e-3;
      EXPECT_LT(rms, tol) << what;
      // The stable dt is a minimum over the same values up to the same round-off.
      EXPECT_NEAR(dt_gpu, dt_cpu, (std::string(prec) == "double" ? 1e-9 : 1e-3) * dt_cpu) << what;
      // It moved: gravity pulled the column down by about g t^2 / 2.
      double max_v = 0;
      for (size_t i = 0; i < b.n_fluid; ++i) max_v = std::max(max_v, std::abs(b.vel[3 * i + dim - 1]));
      EXPECT_GT(max_v, 0.01) << what;
      std::printf("  %-6s %dD  rms(cuda - cpu) / dx = %.3e  (tolerance %.0e)\n", prec, dim, rms, tol);
    }
  }
}

TEST(CudaBackend, RepeatedRunIsBitIdentical) {
  GRIDSPH_REQUIRE_CUDA();
  for (int dim : kDims) {
    const SolverSetup s = small_case(dim);
    for (const char* prec : kModes) {
      const std::string what = std::string(prec) + " " + std::to_string(dim) + "D";
      auto r1 = run_solver(s, "cuda", prec, kSteps, kDt);
      auto r2 = run_solver(s, "cuda", prec, kSteps, kDt);
      const Snapshot a = snap_of(*r1), b = snap_of(*r2);
      EXPECT_EQ(a.pos, b.pos) << what;
      EXPECT_EQ(a.vel, b.vel) << what;
      EXPECT_EQ(a.rho, b.rho) << what;
      EXPECT_EQ(a.p, b.p) << what;
      EXPECT_TRUE(state_of(*r1) == state_of(*r2)) << what;
    }
  }
}

TEST(CudaBackend, ResumeFromCheckpointIsBitIdentical) {
  GRIDSPH_REQUIRE_CUDA();
  for (int dim : kDims) {
    const SolverSetup s = small_case(dim);
    for (const char* prec : kModes) {
      const std::string what = std::string(prec) + " " + std::to_string(dim) + "D";
      auto straight = run_solver(s, "cuda", prec, 50, kDt);
      const std::string saved = state_of(*straight);
      for (int k = 0; k < 50; ++k) {
        straight->begin_step(kDt);
        straight->end_step(kDt);
      }
      auto resumed = make_solver(s, "cuda", prec);
      std::istringstream in(saved);
      resumed->load_state(in);
      EXPECT_TRUE(state_of(*resumed) == saved) << what;
      for (int k = 0; k < 50; ++k) {
        resumed->begin_step(kDt);
        resumed->end_step(kDt);
      }
      const Snapshot a = snap_of(*straight), b = snap_of(*resumed);
      EXPECT_EQ(a.pos, b.pos) << what;
      EXPECT_EQ(a.vel, b.vel) << what;
      EXPECT_TRUE(state_of(*straight) == state_of(*resumed)) << what;
    }
  }
}

// A CPU checkpoint resumes on the GPU (and the other way): the format is HostParticles' for both.
TEST(CudaBackend, CheckpointsMoveBetweenBackends) {
  GRIDSPH_REQUIRE_CUDA();
  const SolverSetup s = small_case(2);
  for (const char* prec : kModes) {
    auto cpu = run_solver(s, "cpu", prec, 20, kDt);
    const std::string saved = state_of(*cpu);
    auto gpu = make_solver(s, "cuda", prec);
    std::istringstream in(saved);
    gpu->load_state(in);
    EXPECT_TRUE(state_of(*gpu) == saved) << prec;
    const Snapshot a = snap_of(*cpu), b = snap_of(*gpu);
    EXPECT_EQ(a.pos, b.pos) << prec;
    EXPECT_EQ(a.vel, b.vel) << prec;
    EXPECT_EQ(a.rho, b.rho) << prec;
    gpu->begin_step(kDt);
    gpu->end_step(kDt);
    expect_no_particle_lost(s, snap_of(*gpu), prec);
  }
}

TEST(CudaBackend, ParticleLeavingTheDomainFailsLikeCpu) {
  GRIDSPH_REQUIRE_CUDA();
  SolverSetup s = small_case(2);
  s.fluid_vel.assign(s.fluid_pos.size(), 0.0);
  s.fluid_vel[0] = -1000.0;  // particle 0 crosses the lower x face (0.02 m away) in one step
  for (const char* prec : kModes) {
    std::string msg_cpu, msg_gpu;
    for (const char* backend : {"cpu", "cuda"}) {
      auto solver = make_solver(s, backend, prec);
      solver->begin_step(0);
      solver->end_step(kDt);
      try {
        solver->begin_step(kDt);
        ADD_FAILURE() << backend << " " << prec << ": no error for a particle outside the domain";
      } catch (const SolverError& e) {
        (std::string(backend) == "cpu" ? msg_cpu : msg_gpu) = e.what();
      }
    }
    EXPECT_NE(msg_gpu.find("fluid particle 0 left the domain at ("), std::string::npos) << msg_gpu;
    // The position (6 digits) can only differ by the backends' round-off; in double it cannot show.
    if (std::string(prec) == "double") EXPECT_EQ(msg_gpu, msg_cpu);
    else EXPECT_EQ(msg_gpu.substr(0, msg_gpu.find(" at (")), msg_cpu.substr(0, msg_cpu.find(" at (")));
  }
}

TEST(CudaBackend, ReportsPhaseTimesAndStorage) {
  GRIDSPH_REQUIRE_CUDA();
  const SolverSetup s = small_case(2);
  auto gpu = run_solver(s, "cuda", "grid", 10, kDt);
  const PhaseTimes t = gpu->times();
  EXPECT_GT(t.search, 0);
  EXPECT_GT(t.density, 0);
  EXPECT_GT(t.forces, 0);
  EXPECT_GT(t.integrate, 0);
  gpu->reset_times();
  EXPECT_EQ(gpu->times().total(), 0);
  auto cpu = make_solver(s, "cpu", "grid");
  EXPECT_GT(gpu->bytes_per_particle(), cpu->bytes_per_particle() * 0.9);
}



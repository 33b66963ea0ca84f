#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include "support/short_runs.hpp"
#include "core/grid_frame.hpp"
#include "core/physics/kernel_list.hpp"
using namespace gridsph;
using namespace gridsph::testing;
namespace gridsph::testing { SolverSetup still_tank_dbg(int dim, const PhysicsParams& scheme, double dx); }
TEST(ZZDebug, Still) {
  if (!std::getenv("DBG")) GTEST_SKIP();
  PhysicsParams p;
  const int opt = std::atoi(std::getenv("DBG"));
  p.alpha = 0.01; p.beta = 0;
  if (opt >= 1) { p.kernel = KernelKind::wendland_c2; }
  if (opt >= 2) { p.density = DensityKind::continuity; }
  if (opt >= 3) { p.diffusion = DiffusionKind::fourtakas; }
  if (opt >= 4) { p.integrator = IntegratorKind::symplectic; p.time_step = TimeStepKind::dualsphysics; }
  if (opt == 0) { p.alpha = 1; p.beta = 1; }
  SolverSetup s = still_tank_dbg(2, p, 0.005);
  auto solver = make_solver(s, "cpu", "double");
  double t = 0, dt_prev = 0; int k = 0;
  double next = 0;
  while (t < 0.5) {
    const double dt = solver->begin_step(dt_prev);
    if (t >= next) {
      Snapshot sn; solver->snapshot(sn);
      double vmax = 0; size_t im = 0;
      for (size_t i = 0; i < sn.n_fluid; ++i) { double v = std::hypot(sn.vel[3*i], sn.vel[3*i+1]); if (v > vmax) vmax = v, im = i; }
      std::printf("t %.4f step %d dt %.3g vmax %.4f at (%.4f %.4f) rho %.2f p %.1f\n", t, k, dt, vmax, sn.pos[3*im], sn.pos[3*im+1], sn.rho[im], sn.p[im]);
      next += 0.05;
    }
    solver->end_step(dt);
    t += dt; dt_prev = dt; ++k;
  }
}

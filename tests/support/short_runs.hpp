#pragma once
// Small cases and short fixed-step runs shared by the solver tests.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "case/case_reader.hpp"
#include "case/particle_builder.hpp"
#include "model/snapshot.hpp"
#include "model/solver.hpp"
#include "run/make_solver.hpp"

namespace gridsph::testing {

// A small 2D dam break (column a x 2a in a tank 4a x 2.5a), a = 0.05715 m, dx = a / n.
inline std::string small_dam_break_toml(int n = 12, double origin = 0.0, double dt = 0.0) {
  const double a = 0.05715;
  std::string s = R"(
[case]
name = "small_dam_break"
dimension = 2
origin = [ORIGIN, ORIGIN]
[domain]
min = [-0.02, -0.02]
max = [0.25, 0.2]
[resolution]
dx = DX
h_factor = 1.3
[[fluid]]
min = [0.0, 0.0]
max = [A, A2]
[tank]
min = [0.0, 0.0]
max = [A4, A25]
[time]
t_end = 1.0
output_interval = 0.01
)";
  auto rep = [&](const std::string& k, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    for (size_t p; (p = s.find(k)) != std::string::npos;) s.replace(p, k.size(), buf);
  };
  rep("ORIGIN", origin);
  rep("DX", a / n);
  rep("A25", 2.5 * a);
  rep("A2", 2 * a);
  rep("A4", 4 * a);
  rep("A", a);
  if (dt > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "dt = %.17g\n", dt);
    s.insert(s.find("output_interval"), buf);
  }
  return s;
}

// A still tank, water depth H = 0.1 m (2D: 0.2 m wide; 3D: 0.1 x 0.06 m), with the [scheme] keys
// given (the case reader sets the mass, the cell size and, for a continuity density, the
// hydrostatic initial density).
inline SolverSetup still_tank(int dim, const std::string& scheme, double dx) {
  const double H = 0.1, L = dim == 2 ? 0.2 : 0.1, W = 0.06;
  auto v = [&](double x, double y, double z) {
    std::ostringstream o;
    o.precision(17);
    o << "[" << x << ", " << y;
    if (dim == 3) o << ", " << z;
    o << "]";
    return o.str();
  };
  const double top = 1.5 * H;
  std::ostringstream t;
  t.precision(17);
  t << "[case]\nname = \"still\"\ndimension = " << dim << "\n[domain]\nmin = " << v(-0.05, -0.05, -0.05)
    << "\nmax = " << (dim == 2 ? v(L + 0.05, top + 0.05, 0) : v(L + 0.05, W + 0.05, top + 0.05))
    << "\n[resolution]\ndx = " << dx << "\nh_factor = 1.3\n[[fluid]]\nmin = " << v(0, 0, 0)
    << "\nmax = " << (dim == 2 ? v(L, H, 0) : v(L, W, H)) << "\n[tank]\nmin = " << v(0, 0, 0)
    << "\nmax = " << (dim == 2 ? v(L, top, 0) : v(L, W, top)) << "\n[time]\nt_end = 1\n[scheme]\n" << scheme
    << "\n";
  return build_setup(read_case_string(t.str(), "<still tank>"));
}

// Runs `steps` steps with dt fixed_dt (> 0) or the stable one, and returns the state.
inline Snapshot run_steps(const SolverSetup& setup, const std::string& precision, int steps, double fixed_dt,
                          int threads = 1, const std::string& backend = "cpu") {
  SolverSetup s = setup;
  s.threads = threads;
  auto solver = make_solver(s, backend, precision);
  double dt_prev = 0;
  for (int k = 0; k < steps; ++k) {
    const double dt_stable = solver->begin_step(dt_prev);
    const double dt = fixed_dt > 0 ? fixed_dt : dt_stable;
    solver->end_step(dt);
    dt_prev = dt;
  }
  Snapshot snap;
  solver->snapshot(snap);
  return snap;
}

// Runs the solver until t >= t_end with the stable dt (a particle leaving the domain or a
// non-finite value throws SolverError), then one more density/force pass so that the snapshot's
// densities and velocities belong to the same time.
inline Snapshot run_until(Solver& solver, double t_end) {
  double t = 0, dt_prev = 0;
  while (t < t_end) {
    const double dt = solver.begin_step(dt_prev);
    solver.end_step(dt);
    t += dt;
    dt_prev = dt;
  }
  solver.begin_step(dt_prev);
  Snapshot s;
  solver.snapshot(s);
  return s;
}

// RMS distance between the fluid particles of two snapshots of the same case.
inline double rms_position_difference(const Snapshot& a, const Snapshot& b) {
  double s = 0;
  for (size_t i = 0; i < a.n_fluid; ++i)
    for (int d = 0; d < 3; ++d) {
      const double e = a.pos[3 * i + d] - b.pos[3 * i + d];
      s += e * e;
    }
  return std::sqrt(s / double(a.n_fluid));
}

}  // namespace gridsph::testing

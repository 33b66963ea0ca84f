// Particle generation and derived constants: exact counts, the gap to the walls, the mass
// calibration, the origin translation, and the shipped cases.
#include <gtest/gtest.h>

#include <cmath>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "core/kernel.hpp"
#include "support/source_files.hpp"

using gridsph::testing::source_file;

namespace gridsph {
namespace {

CaseConfig small_case(bool open_top = true) {
  CaseConfig c;
  c.source = "small";
  c.dim = 2;
  c.domain = {{-0.5, -0.5, 0}, {1.5, 1.5, 0}};
  c.dx = 0.1;
  c.fluid = {{{0, 0, 0}, {0.4, 0.3, 0}}};
  TankSpec t;
  t.inner = {{0, 0, 0}, {0.6, 0.5, 0}};
  t.layers = 1;
  t.open_top = open_top;
  c.tank = t;
  c.physics.gravity = {0, -9.81, 0};
  return c;
}

// Smallest distance from any fluid particle to any boundary particle (brute force).
double min_gap(const SolverSetup& s) {
  double best = 1e300;
  const int D = s.dim;
  for (size_t i = 0; i < s.n_fluid(); ++i)
    for (size_t j = 0; j < s.n_boundary(); ++j) {
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        double e = s.fluid_pos[i * D + d] - s.boundary_pos[j * D + d];
        r2 += e * e;
      }
      best = std::min(best, r2);
    }
  return std::sqrt(best);
}

TEST(CaseBuilder, ExactCountsOfASmallCase) {
  // Fluid [0,0.4]x[0,0.3] at dx 0.1: x = 0.05..0.35 (4), y = 0.05..0.25 (3): 12.
  // Tank inner [0,0.6]x[0,0.5], 1 layer: columns x = -0.05..0.65 (8), rows y = -0.05..0.45 (6)
  // when open, minus the inner 6 x 5 = 30: 48 - 30 = 18 (the floor row of 8 and 2 x 5 sides).
  SolverSetup s = build_setup(small_case());
  EXPECT_EQ(s.n_fluid(), 12u);
  EXPECT_EQ(s.n_boundary(), 18u);
  // Closed: one more row of 8 on top: 26.
  EXPECT_EQ(build_setup(small_case(false)).n_boundary(), 26u);
  // The first fluid particle and the tank's lower-left corner particle.
  EXPECT_DOUBLE_EQ(s.fluid_pos[0], 0.05);
  EXPECT_DOUBLE_EQ(s.fluid_pos[1], 0.05);
  EXPECT_DOUBLE_EQ(s.boundary_pos[0], -0.05);
  EXPECT_DOUBLE_EQ(s.boundary_pos[1], -0.05);
  // Default layers: ceil(2 h/dx) = ceil(2.6) = 3: columns 6 + 6 = 12, rows 5 + 3 = 8: 96 - 30 = 66.
  CaseConfig c = small_case();
  c.tank->layers = 0;
  EXPECT_EQ(build_setup(c).n_boundary(), 66u);
}

TEST(CaseBuilder, OverlappingFluidBoxesDoNotDuplicate) {
  CaseConfig c = small_case();
  // Anchored at x = 0.2: x = 0.25, 0.35 lie in the first box and are skipped; 0.45, 0.55 x 3 rows added.
  c.fluid.push_back({{0.2, 0, 0}, {0.6, 0.3, 0}});
  EXPECT_EQ(build_setup(c).n_fluid(), 18u);
}

TEST(CaseBuilder, WallsAndRemovalNearBoundary) {
  CaseConfig c = small_case();
  // A wall box holding the single point (0.37, 0.05): fluid (0.35, 0.05) is 0.02 away (< dx/2,
  // removed), (0.45, ...) is outside the fluid box anyway, (0.25, 0.05) is 0.12 away (kept).
  c.walls.push_back({{0.32, 0, 0}, {0.42, 0.1, 0}});
  SolverSetup s = build_setup(c);
  EXPECT_EQ(s.n_boundary(), 19u);
  EXPECT_EQ(s.n_fluid(), 11u);
  EXPECT_GE(min_gap(s), 0.5 * c.dx);
}

// Brute force against the builder's hashed removal, also with mesh walls (the ramp's slope cuts
// the lattice at an angle) and a height map's.
TEST(CaseBuilder, NoFluidWithinHalfDxOfABoundaryInShippedCases) {
  for (const char* name : {"dam_break_2d", "hydrostatic_tank_2d", "dam_break_3d", "dam_break_ramp_3d", "beach_3d"}) {
    CaseConfig c = read_case_file(source_file(std::string("cases/") + name + ".toml"));
    SolverSetup s = build_setup(c);
    EXPECT_GE(min_gap(s), 0.5 * c.dx * (1 - 1e-12)) << name;
  }
}

// Density at a fluid particle whose kernel support lies wholly inside the fluid lattice.
double density_at_centre(const SolverSetup& s, const double* x) {
  const int D = s.dim;
  double rho = 0;
  auto W1 = CubicSpline<1, double>::make(s.physics.h);
  auto W2 = CubicSpline<2, double>::make(s.physics.h);
  auto W3 = CubicSpline<3, double>::make(s.physics.h);
  for (size_t j = 0; j < s.n_fluid(); ++j) {
    double r2 = 0;
    for (int d = 0; d < D && d < 3; ++d) r2 += (s.fluid_pos[j * D + d] - x[d]) * (s.fluid_pos[j * D + d] - x[d]);
    rho += s.physics.mass * (D == 1 ? W1.w(r2) : D == 2 ? W2.w(r2) : W3.w(r2));
  }
  return rho;
}

TEST(CaseBuilder, MassCalibrationGivesRho0OnAFullLattice) {
  for (int dim = 1; dim <= 3; ++dim)
    for (double hf : {1.0, 1.3, 2.0}) {
      CaseConfig c;
      c.source = "lattice";
      c.dim = dim;
      c.dx = 0.01;
      c.h_factor = hf;
      c.physics.rho0 = 998.0;
      c.physics.c0 = 10;
      c.physics.gravity = {0, 0, 0};
      const double L = 11 * c.dx;  // 11 points per axis; the centre one sees 5 on each side > 2h/dx
      c.fluid.resize(1);
      for (int d = 0; d < dim; ++d) c.domain.min[d] = -1, c.domain.max[d] = 1, c.fluid[0].max[d] = L;
      SolverSetup s = build_setup(c);
      const double centre[3] = {5.5 * c.dx, 5.5 * c.dx, 5.5 * c.dx};
      EXPECT_NEAR(density_at_centre(s, centre), 998.0, 998.0 * 1e-12) << dim << "D, h = " << hf << " dx";
      EXPECT_DOUBLE_EQ(s.physics.mass, 998.0 / lattice_kernel_sum(dim, c.dx, hf * c.dx));
    }
}

TEST(CaseBuilder, OriginMovesEveryParticleByExactlyOrigin) {
  CaseConfig c;
  c.source = "origin";
  c.dim = 3;
  c.dx = 0.05;
  c.domain = {{-0.3, -0.3, -0.3}, {0.5, 0.5, 0.5}};
  c.fluid = {{{0, 0, 0}, {0.2, 0.15, 0.1}}};
  TankSpec t;
  t.inner = {{0, 0, 0}, {0.2, 0.2, 0.2}};
  c.tank = t;
  c.physics.gravity = {0, 0, -9.81};
  SolverSetup a = build_setup(c);
  c.origin = {1234.5678, -0.001, 3.3};
  SolverSetup b = build_setup(c);
  ASSERT_EQ(a.fluid_pos.size(), b.fluid_pos.size());
  ASSERT_EQ(a.boundary_pos.size(), b.boundary_pos.size());
  for (size_t i = 0; i < a.fluid_pos.size(); ++i) EXPECT_EQ(b.fluid_pos[i], a.fluid_pos[i] + c.origin[i % 3]);
  for (size_t i = 0; i < a.boundary_pos.size(); ++i) EXPECT_EQ(b.boundary_pos[i], a.boundary_pos[i] + c.origin[i % 3]);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(b.grid_origin[d], c.domain.min[d] + c.origin[d]);
    EXPECT_EQ(b.ncell[d], a.ncell[d]);
  }
}

TEST(CaseBuilder, DerivedConstants) {
  CaseConfig c = small_case();
  SolverSetup s = build_setup(c);
  const double h = 1.3 * 0.1, H = 0.3;  // fluid height
  EXPECT_DOUBLE_EQ(s.physics.h, h);
  EXPECT_DOUBLE_EQ(s.cell_size, 2 * h * (1 + 1.0 / (1 << 20)));
  EXPECT_EQ(s.ncell[0], int(std::ceil(2.0 / s.cell_size)));
  EXPECT_EQ(s.ncell[2], 1);
  EXPECT_DOUBLE_EQ(s.physics.c0, 10 * std::sqrt(9.81 * H));
  EXPECT_DOUBLE_EQ(s.physics.B, s.physics.c0 * s.physics.c0 * 1000 / 7);
  EXPECT_DOUBLE_EQ(s.physics.phi, 0.1 * h);
  EXPECT_DOUBLE_EQ(s.physics.wall_D, 5 * 9.81 * H);
  EXPECT_DOUBLE_EQ(s.physics.wall_r0, 0.1);
  EXPECT_DOUBLE_EQ(s.physics.gravity[1], -9.81);
  EXPECT_TRUE(s.fluid_vel.empty());
  CaseSummary sum = summarize(c, s, 100);
  EXPECT_EQ(sum.n_fluid, 12u);
  EXPECT_DOUBLE_EQ(sum.memory_bytes, 30 * 100.0);
  EXPECT_DOUBLE_EQ(sum.dt_estimate, 0.2 * h / (s.physics.c0 * (1 + 0.6 * s.physics.alpha)));
}

TEST(CaseBuilder, NoGravityNeedsC0) {
  CaseConfig c = small_case();
  c.physics.gravity = {0, 0, 0};
  try {
    build_setup(c);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, "physics.c0");
  }
  c.physics.c0 = 20;
  SolverSetup s = build_setup(c);
  EXPECT_DOUBLE_EQ(s.physics.c0, 20);
  EXPECT_DOUBLE_EQ(s.physics.wall_D, 0.1 * 400);  // no g H scale: 0.1 c0^2
}

TEST(CaseBuilder, ShippedCasesParseAndBuild) {
  struct Expect {
    const char* name;
    size_t fluid, boundary;
  };
  for (const Expect& e : {Expect{"dam_break_2d", 2048, 1362}, Expect{"dam_break_2d_fine", 12800, 3378},
                          Expect{"dam_break_3d", 8192, 45900}, Expect{"hydrostatic_tank_2d", 625, 315}}) {
    CaseConfig c = read_case_file(source_file(std::string("cases/") + e.name + ".toml"));
    SolverSetup s = build_setup(c);
    EXPECT_EQ(c.name, e.name);
    EXPECT_EQ(s.n_fluid(), e.fluid) << e.name;
    EXPECT_EQ(s.n_boundary(), e.boundary) << e.name;
    // The effective case written to a run folder reads back and builds the same particles.
    SolverSetup s2 = build_setup(read_case_string(write_case_toml(c), c.source));
    EXPECT_EQ(s2.fluid_pos, s.fluid_pos) << e.name;
    EXPECT_EQ(s2.boundary_pos, s.boundary_pos) << e.name;
  }
}

}  // namespace
}  // namespace gridsph

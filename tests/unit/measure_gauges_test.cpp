// The dam-break gauges' reference (tests/support/gauges_reference.hpp, which the solver's own
// gauges are tested against in tests/backend/gauge_measure_test.cpp) on synthetic lattices whose
// answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/kernel.hpp"
#include "measure/gauges.hpp"
#include "support/gauges_reference.hpp"

using gridsph::GaugeContext;
using gridsph::GaugeSpec;
using gridsph::Snapshot;

namespace {

constexpr double kDx = 0.01, kA = 0.1, kRho0 = 1000.0, kG = 9.81;

void add_particle(Snapshot& s, double x, double y, double z, bool fluid) {
  s.pos.insert(s.pos.end(), {x, y, z});
  s.vel.insert(s.vel.end(), {0.0, 0.0, 0.0});
  s.rho.push_back(kRho0);
  s.p.push_back(0.0);
  s.id.push_back(uint32_t(s.id.size()));
  s.type.push_back(fluid ? 0 : 1);
  (fluid ? s.n_fluid : s.n_boundary)++;
}

// A column nx x ny (x nz in 3D) of fluid particles at cell centres (i + 1/2) dx from (0,0,0),
// hydrostatic pressure rho0 g (top - y), followed by one row of boundary particles below.
Snapshot column(int dim, int nx, int ny, int nz = 1) {
  Snapshot s;
  s.dim = dim;
  const int nv = dim == 3 ? nz : ny;  // particles along the vertical axis
  const double top = nv * kDx;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < (dim == 3 ? ny : nv); ++j)
      for (int k = 0; k < (dim == 3 ? nz : 1); ++k) {
        const double x = (i + 0.5) * kDx, y = (j + 0.5) * kDx, z = dim == 3 ? (k + 0.5) * kDx : 0.0;
        add_particle(s, x, y, z, true);
        s.p.back() = kRho0 * kG * (top - (dim == 3 ? z : y));
      }
  for (int i = 0; i < nx; ++i) add_particle(s, (i + 0.5) * kDx, dim == 3 ? 0.0 : -0.5 * kDx, dim == 3 ? -0.5 * kDx : 0.0, false);
  return s;
}

GaugeContext context(int dim) {
  GaugeContext c;
  c.dim = dim;
  c.h = 1.3 * kDx;
  c.dx = kDx;
  c.mass = kRho0 * std::pow(kDx, dim);
  c.g = kG;
  return c;
}

GaugeSpec spec() {
  GaugeSpec g;
  g.a = kA;
  return g;
}

double col(const std::vector<double>& row, const GaugeSpec& g, int dim, const std::string& name) {
  const auto cols = gridsph::gauge_columns(g, dim);
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return row.at(i);
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

}  // namespace

TEST(MeasureGauges, Columns) {
  GaugeSpec g;
  g.probes = {{"P1", {}}, {"wall", {}}};
  EXPECT_EQ(gridsph::gauge_columns(g, 2), (std::vector<std::string>{"t", "T", "x_front", "Z", "h_column", "H",
                                                                     "p_P1", "p_wall", "E_kin", "x_com", "y_com"}));
  EXPECT_EQ(gridsph::gauge_columns(g, 3).back(), "z_com");
  EXPECT_EQ(gridsph::gauge_columns(g, 3).size(), 12u);
}

TEST(MeasureGauges, FullColumn2D) {
  Snapshot s = column(2, 10, 20);  // a x 2a
  s.t = 0.5;
  const auto g = spec();
  const auto r = gridsph::testing::reference_gauges(s, g, context(2));
  ASSERT_EQ(r.size(), gridsph::gauge_columns(g, 2).size());
  EXPECT_EQ(col(r, g, 2, "t"), 0.5);
  EXPECT_NEAR(col(r, g, 2, "T"), 0.5 * std::sqrt(2 * kG / kA), 1e-12);
  EXPECT_NEAR(col(r, g, 2, "x_front"), kA, 1e-12);  // the last particle centre + dx/2
  EXPECT_NEAR(col(r, g, 2, "Z"), 1.0, 1e-12);
  EXPECT_NEAR(col(r, g, 2, "h_column"), 2 * kA, 1e-12);
  EXPECT_NEAR(col(r, g, 2, "H"), 1.0, 1e-12);
  EXPECT_EQ(col(r, g, 2, "E_kin"), 0.0);
  EXPECT_NEAR(col(r, g, 2, "x_com"), kA / 2, 1e-12);
  EXPECT_NEAR(col(r, g, 2, "y_com"), kA, 1e-12);
}

TEST(MeasureGauges, ColumnBandAndCollapsedLayout) {
  // A staircase: column i has 20 - i particles; the band [0, 2dx] sees the two tallest.
  // (Steeper steps would leave the corner particle with < 4 neighbours: stray by definition.)
  Snapshot s;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 20 - i; ++j) add_particle(s, (i + 0.5) * kDx, (j + 0.5) * kDx, 0, true);
  auto g = spec();
  auto r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_NEAR(col(r, g, 2, "h_column"), 20 * kDx, 1e-12);
  EXPECT_NEAR(col(r, g, 2, "H"), 20 * kDx / (2 * kA), 1e-12);
  g.column_wall_x = 3 * kDx;  // band [3dx, 5dx] holds columns 3 (17 high) and 4 (16 high)
  r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_NEAR(col(r, g, 2, "h_column"), 17 * kDx, 1e-12);
  g.column_band = 0.6 * kDx;  // [3dx, 3.6dx]: column 3 only
  r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_NEAR(col(r, g, 2, "h_column"), 17 * kDx, 1e-12);
  g.column_wall_x = 3.7 * kDx;  // [3.7dx, 4.3dx]: no particle centre
  r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_EQ(col(r, g, 2, "h_column"), 0.0);
  g.column_band = 0;
  g.column_wall_x = 20 * kDx;  // nothing there
  r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_EQ(col(r, g, 2, "h_column"), 0.0);
}

TEST(MeasureGauges, StrayParticlesAreIgnored) {
  const Snapshot s = column(2, 10, 20);
  const auto g = spec();
  const auto base = gridsph::testing::reference_gauges(s, g, context(2));
  // Insert two lone fluid droplets (fluid must come first): far ahead and high above the wall.
  Snapshot t;
  t.dim = 2;
  for (size_t i = 0; i < s.n_fluid; ++i) add_particle(t, s.pos[3 * i], s.pos[3 * i + 1], 0, true);
  add_particle(t, 0.5, 0.02, 0, true);
  add_particle(t, 0.005, 0.5, 0, true);
  const auto r = gridsph::testing::reference_gauges(t, g, context(2));
  EXPECT_EQ(col(r, g, 2, "x_front"), col(base, g, 2, "x_front"));
  EXPECT_EQ(col(r, g, 2, "h_column"), col(base, g, 2, "h_column"));
  // ... but they are fluid mass: the centre of mass moves.
  EXPECT_GT(col(r, g, 2, "x_com"), col(base, g, 2, "x_com"));
}

TEST(MeasureGauges, OriginTranslationInvariant) {
  auto g = spec();
  g.probes = {{"bulk", {0.0437, 0.0713, 0}}, {"wall", {0.0, 0.03, 0}}, {"dry", {0.5, 0.5, 0}}};
  Snapshot s = column(2, 10, 20);
  for (size_t i = 0; i < s.n_fluid; ++i) s.vel[3 * i] = 0.01 * double(i % 7);
  const auto c0 = context(2);
  const auto r0 = gridsph::testing::reference_gauges(s, g, c0);
  auto c1 = c0;
  c1.origin[0] = 123.25;
  c1.origin[1] = -47.5;
  c1.origin[2] = 9.0;  // unused axis in 2D
  Snapshot t = s;
  for (size_t i = 0; i < t.size(); ++i) {
    t.pos[3 * i] += c1.origin[0];
    t.pos[3 * i + 1] += c1.origin[1];
  }
  const auto r1 = gridsph::testing::reference_gauges(t, g, c1);
  ASSERT_EQ(r0.size(), r1.size());
  for (size_t i = 0; i < r0.size(); ++i) {
    if (std::isnan(r0[i])) {
      EXPECT_TRUE(std::isnan(r1[i])) << i;
    } else {
      EXPECT_NEAR(r1[i], r0[i], 1e-9 * std::max(1.0, std::abs(r0[i]))) << gridsph::gauge_columns(g, 2)[i];
    }
  }
  EXPECT_TRUE(std::isnan(col(r0, g, 2, "p_dry")));
}

TEST(MeasureGauges, ProbeInterpolatesLinearField) {
  auto g = spec();
  g.probes = {{"sym", {0.05, 0.1, 0}}, {"off", {0.0437, 0.0713, 0}}};
  const Snapshot s = column(2, 10, 20);
  const auto r = gridsph::testing::reference_gauges(s, g, context(2));
  for (const auto& pr : g.probes) {
    const double exact = kRho0 * kG * (2 * kA - pr.position[1]);
    const double got = col(r, g, 2, "p_" + pr.name);
    EXPECT_NEAR(got, exact, 0.01 * exact) << pr.name;
  }
  // At a point of the lattice's symmetry the weights are symmetric: exact up to rounding.
  EXPECT_NEAR(col(r, g, 2, "p_sym"), kRho0 * kG * (2 * kA - 0.1), 1e-9);
}

TEST(MeasureGauges, KineticEnergyAndCentreOfMassExact) {
  Snapshot s;
  double ekin = 0, sx = 0, sy = 0;
  const auto c = context(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) {
    const double x = u(rng), y = u(rng);
    add_particle(s, x, y, 0, true);
    const double vx = u(rng), vy = u(rng);
    s.vel[3 * i] = vx;
    s.vel[3 * i + 1] = vy;
    ekin += 0.5 * c.mass * (vx * vx + vy * vy);
    sx += x;
    sy += y;
  }
  add_particle(s, 5, 5, 0, false);
  s.vel[3 * 50] = 100;  // a moving boundary particle is no fluid energy
  const auto g = spec();
  const auto r = gridsph::testing::reference_gauges(s, g, c);
  EXPECT_NEAR(col(r, g, 2, "E_kin"), ekin, 1e-12 * ekin);
  EXPECT_NEAR(col(r, g, 2, "x_com"), sx / 50, 1e-14);
  EXPECT_NEAR(col(r, g, 2, "y_com"), sy / 50, 1e-14);
}

TEST(MeasureGauges, Column3D) {
  Snapshot s = column(3, 5, 4, 10);  // 0.05 x 0.04 x 0.1
  auto g = spec();
  g.a = 0.05;
  g.probes = {{"mid", {0.02, 0.02, 0.04}}};
  const auto r = gridsph::testing::reference_gauges(s, g, context(3));
  ASSERT_EQ(r.size(), gridsph::gauge_columns(g, 3).size());
  EXPECT_NEAR(col(r, g, 3, "x_front"), 0.05, 1e-12);
  EXPECT_NEAR(col(r, g, 3, "h_column"), 0.1, 1e-12);
  EXPECT_NEAR(col(r, g, 3, "H"), 1.0, 1e-12);
  EXPECT_NEAR(col(r, g, 3, "x_com"), 0.025, 1e-12);
  EXPECT_NEAR(col(r, g, 3, "y_com"), 0.02, 1e-12);
  EXPECT_NEAR(col(r, g, 3, "z_com"), 0.05, 1e-12);
  const double exact = kRho0 * kG * (0.1 - 0.04);
  EXPECT_NEAR(col(r, g, 3, "p_mid"), exact, 0.01 * exact);
}

TEST(MeasureGauges, NoFluidAndNoScale) {
  Snapshot s;
  add_particle(s, 0, 0, 0, false);
  GaugeSpec g;  // a = 0: no Z, H, T
  const auto r = gridsph::testing::reference_gauges(s, g, context(2));
  EXPECT_TRUE(std::isnan(col(r, g, 2, "T")));
  EXPECT_TRUE(std::isnan(col(r, g, 2, "x_front")));
  EXPECT_TRUE(std::isnan(col(r, g, 2, "Z")));
  EXPECT_EQ(col(r, g, 2, "h_column"), 0.0);
  EXPECT_TRUE(std::isnan(col(r, g, 2, "H")));
  EXPECT_EQ(col(r, g, 2, "E_kin"), 0.0);
  EXPECT_TRUE(std::isnan(col(r, g, 2, "x_com")));
}

// The hashed neighbour search against brute force on a random cloud (both the front criterion
// and the probe depend on finding exactly the particles within 2h).
TEST(MeasureGauges, HashMatchesBruteForce) {
  for (int dim : {2, 3}) {
    Snapshot s;
    s.dim = dim;
    std::mt19937 rng(11 + dim);
    // About 5 (2D) and 45 (3D) neighbours within 2h on average; the thresholds sit near that.
    const double l = dim == 3 ? 0.1 : 0.5;
    std::uniform_real_distribution<double> u(-0.6 * l, 0.4 * l);
    for (int i = 0; i < 600; ++i) {
      add_particle(s, u(rng), u(rng), dim == 3 ? u(rng) : 0.0, true);
      s.p.back() = 1000 * u(rng);
      s.rho.back() = 1000 + 50 * u(rng);
    }
    const auto c = context(dim);
    GaugeSpec g;
    g.front_min_neighbours = dim == 3 ? 45 : 6;
    g.probes = {{"q", {0.01, -0.02, 0.03}}};
    const auto r = gridsph::testing::reference_gauges(s, g, c);

    const double s2 = 4 * c.h * c.h;
    double front = -1e300, num = 0, den = 0;
    const auto k = gridsph::CubicSpline<3, double>::make(c.h);  // norm cancels in Shepard
    for (size_t i = 0; i < s.n_fluid; ++i) {
      int n = 0;
      for (size_t j = 0; j < s.n_fluid; ++j) {
        double r2 = 0;
        for (int d = 0; d < 3; ++d) r2 += std::pow(s.pos[3 * i + d] - s.pos[3 * j + d], 2);
        n += (i != j && r2 < s2);
      }
      if (n >= g.front_min_neighbours) front = std::max(front, s.pos[3 * i]);
      double r2 = 0;
      for (int d = 0; d < 3; ++d) r2 += std::pow(s.pos[3 * i + d] - (d < dim ? g.probes[0].position[d] : 0.0), 2);
      num += k.w(r2) / s.rho[i] * s.p[i];
      den += k.w(r2) / s.rho[i];
    }
    EXPECT_EQ(col(r, g, dim, "x_front"), front + 0.5 * kDx) << dim;
    ASSERT_GT(den, 0);
    EXPECT_NEAR(col(r, g, dim, "p_q"), num / den, 1e-9 * std::abs(num / den) + 1e-9) << dim;
  }
}

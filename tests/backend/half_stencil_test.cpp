// The CPU's symmetric, vectorised pair passes (src/cpu/half_stencil.hpp) give the same density,
// acceleration and time-step bound as the scalar reference of core/interaction.hpp (the GPU's
// loop), for every policy in 1D, 2D and 3D, up to the reassociation of the sums, and the same
// bits with 1 and 2 threads. The particle set is
// a jittered lattice with random velocities and densities, fluid and walls, so every branch of
// the pair physics (approaching and receding pairs, the wall repulsion, pairs outside 2h, rows
// that end at the arrays' end) is taken; gamma = 5 covers the EOS's pow path.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/constants.hpp"
#include "core/interaction.hpp"
#include "core/precision.hpp"
#include "cpu/cell_sort.hpp"
#include "core/policy_list.hpp"
#include "cpu/half_stencil.hpp"

using namespace gridsph;

namespace {

template <class T>
struct SetOf {  // one sorted particle set in a policy's storage
  std::vector<T> x[3];
  std::vector<int32_t> cell[3];
  std::vector<int32_t> lin, start;
};

template <class P, int D>
void fill(SetOf<typename P::Coord>& s, const std::vector<Vec<D, double>>& pos, const GridFrame<D>& g) {
  const int n = int(pos.size());
  std::vector<typename P::Coord> x[D];
  std::vector<int32_t> cell[D], lin(n);
  for (int d = 0; d < D; ++d) {
    x[d].resize(n);
    cell[d].resize(n);
  }
  typename P::Coord* xs[D];
  int32_t* cs[D];
  for (int d = 0; d < D; ++d) {
    xs[d] = x[d].data();
    cs[d] = cell[d].data();
  }
  for (int i = 0; i < n; ++i) {
    const auto p = P::template from_double<D>(pos[i], g);
    P::template store<D>(xs, cs, i, p);
    lin[i] = g.linear(P::cell_of(p, g));
  }
  CellSorter sorter;
  std::vector<int32_t> perm;
  sorter.sort(lin.data(), n, int(g.cell_count()), 1, s.start, perm);
  s.lin.resize(n);
  for (int d = 0; d < D; ++d) {
    s.x[d].resize(n);
    s.cell[d].resize(n);
  }
  for (int k = 0; k < n; ++k) {
    s.lin[k] = lin[perm[k]];
    for (int d = 0; d < D; ++d) {
      s.x[d][k] = x[d][perm[k]];
      s.cell[d][k] = cell[d][perm[k]];
    }
  }
}

template <class P, int D>
void check_rows_match_reference(double gamma, double origin) {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  const double dx = 0.01, h = 1.3 * dx;
  GridFrame<D> g;
  for (int d = 0; d < D; ++d) {
    g.origin[d] = origin;
    g.n[d] = D == 3 ? 6 : (D == 2 ? 12 : 40);
  }
  g.cell_size = 2 * h * (1 + kCellMargin);
  g.inv_cell_size = 1 / g.cell_size;
  const double len = g.n[0] * g.cell_size;

  PhysicsParams pp;
  pp.dx = dx;
  pp.h = h;
  pp.rho0 = 1000;
  pp.mass = std::pow(dx, D) * pp.rho0;
  pp.c0 = 20;
  pp.gamma = gamma;
  pp.B = pp.c0 * pp.c0 * pp.rho0 / gamma;
  pp.phi = 0.1 * h;
  pp.gravity[D - 1] = -9.81;
  pp.wall_D = 5;
  pp.wall_r0 = dx;
  pp.wall_viscosity = true;
  const auto k = Constants<Real, D>::make(pp);

  // Fluid on a jittered lattice in the domain's interior, one wall layer along the lower x face.
  std::mt19937 rng(7 + D);
  std::uniform_real_distribution<double> jit(-0.3 * dx, 0.3 * dx), vel(-1, 1), rho(980, 1030);
  std::vector<Vec<D, double>> fp, bp;
  const int m = int((len - 2 * dx) / dx);
  const int per_axis[3] = {m, D > 1 ? m : 1, D > 2 ? m : 1};
  for (int c = 0; c < per_axis[2]; ++c)
    for (int b = 0; b < per_axis[1]; ++b)
      for (int a = 0; a < per_axis[0]; ++a) {
        const int idx[3] = {a, b, c};
        Vec<D, double> p;
        for (int d = 0; d < D; ++d) p[d] = origin + dx * (1.5 + idx[d]) + jit(rng);
        fp.push_back(p);
      }
  for (int b = 0; b < per_axis[1]; ++b)
    for (int c = 0; c < per_axis[2]; ++c) {
      Vec<D, double> p;
      p[0] = origin + 0.6 * dx;
      if (D > 1) p[1] = origin + dx * (1.5 + b);
      if (D > 2) p[2] = origin + dx * (1.5 + c);
      bp.push_back(p);
    }
  SetOf<typename P::Coord> fs, bs;
  fill<P, D>(fs, fp, g);
  fill<P, D>(bs, bp, g);

  const int n = int(fp.size());
  std::vector<Vel> v[D];
  std::vector<Real> a[D], rhov(n), pv(n), dtc(n), prv(n), cv(n);
  for (int d = 0; d < D; ++d) {
    v[d].resize(n);
    a[d].resize(n);
    for (auto& x : v[d]) x = Vel(vel(rng));
  }
  for (int i = 0; i < n; ++i) {
    rhov[i] = Real(rho(rng));
    pv[i] = k.eos.pressure(rhov[i]);
    prv[i] = pressure_term(rhov[i], pv[i]);
    cv[i] = k.eos.sound_speed(rhov[i]);
  }
  std::vector<uint32_t> id(n);
  FluidView<P, D> f;
  f.n = n;
  BoundaryView<P, D> bv;
  bv.n = int(bp.size());
  for (int d = 0; d < D; ++d) {
    f.x[d] = fs.x[d].data();
    f.cell[d] = fs.cell[d].data();
    f.v[d] = v[d].data();
    f.a[d] = a[d].data();
    bv.x[d] = bs.x[d].data();
    bv.cell[d] = bs.cell[d].data();
  }
  f.rho = rhov.data();
  f.p = pv.data();
  f.dtc = dtc.data();
  f.lin = fs.lin.data();
  f.id = id.data();
  const CellTable fc{fs.start.data()}, bc{bs.start.data()};

  // The symmetric passes over the whole set, with 1 and with 2 threads.
  auto run_half = [&](int threads, std::vector<Real>& rho_out, std::vector<Real> (&acc)[D],
                      std::vector<Real>& mu) {
    std::vector<Real> own(n, Real(0)), prev(n, Real(0));
    cpu::for_each_layer<D>(g, fs.start.data(), bs.start.data(), threads, [&](int i, const auto& rows) {
      cpu::density_half<P, D>(i, rows, f, cpu::Split<Real>{own.data(), prev.data()}, bv, g, k);
    });
    rho_out.resize(n);
    for (int i = 0; i < n; ++i) rho_out[i] = k.mass * (k.kernel.w(Real(0)) + (own[i] + prev[i]));
    std::vector<Real> a_own[D], a_prev[D], mu_own(n, Real(0)), mu_prev(n, Real(0));
    cpu::Split<Real> split[D];
    for (int d = 0; d < D; ++d) {
      a_own[d].assign(n, Real(0));
      a_prev[d].assign(n, Real(0));
      split[d] = {a_own[d].data(), a_prev[d].data()};
    }
    cpu::for_each_layer<D>(g, fs.start.data(), bs.start.data(), threads, [&](int i, const auto& rows) {
      cpu::force_half<P, D>(i, rows, f, prv.data(), cv.data(), split,
                            cpu::Split<Real>{mu_own.data(), mu_prev.data()}, bv, g, k);
    });
    mu.resize(n);
    for (int d = 0; d < D; ++d) acc[d].resize(n);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < D; ++d) acc[d][i] = a_own[d][i] + a_prev[d][i];
      mu[i] = gmax(mu_own[i], mu_prev[i]);
    }
  };
  std::vector<Real> rho1, rho2, acc1[D], acc2[D], mu1, mu2;
  run_half(1, rho1, acc1, mu1);
  run_half(2, rho2, acc2, mu2);
  EXPECT_TRUE(rho1 == rho2) << P::name << " D=" << D << ": density depends on the thread count";
  for (int d = 0; d < D; ++d)
    EXPECT_TRUE(acc1[d] == acc2[d]) << P::name << " D=" << D << ": forces depend on the thread count";
  EXPECT_TRUE(mu1 == mu2);

  const double tol = sizeof(Real) == 8 ? 1e-12 : 2e-5;
  int walls_felt = 0;
  for (int i = 0; i < n; ++i) {
    const double r_ref = density_of<P, D>(i, f, fc, bv, bc, g, k);
    ASSERT_NEAR(double(rho1[i]), r_ref, tol * r_ref) << P::name << " D=" << D << " particle " << i;
    const auto ref = force_of<P, D>(i, f, fc, bv, bc, g, k);
    Vec<D, Real> a;
    for (int d = 0; d < D; ++d) a[d] = acc1[d][i];
    const auto row = finish_force<Real, D>(k, a, cv[i], mu1[i]);
    double amag = 0;
    for (int d = 0; d < D; ++d) amag += double(ref.a[d]) * double(ref.a[d]);
    amag = std::sqrt(amag);
    for (int d = 0; d < D; ++d)
      ASSERT_NEAR(double(row.a[d]), double(ref.a[d]), tol * 10 * (amag + 1))
          << P::name << " D=" << D << " gamma=" << gamma << " particle " << i << " axis " << d;
    ASSERT_NEAR(double(row.dt), double(ref.dt), tol * 10 * double(ref.dt));
    if (std::fabs(double(ref.a[0])) > 50) ++walls_felt;
  }
  EXPECT_GT(walls_felt, 0) << "the wall layer never pushed: the test would not cover wall_pair";
}

template <class P>
void all_dims(double gamma, double origin) {
  check_rows_match_reference<P, 1>(gamma, origin);
  check_rows_match_reference<P, 2>(gamma, origin);
  check_rows_match_reference<P, 3>(gamma, origin);
}

}  // namespace

TEST(HalfStencil, MatchScalarReference) {
#define GRIDSPH_ROWS_CASE(P) all_dims<P>(7.0, 0.0);
  GRIDSPH_FOR_EACH_POLICY(GRIDSPH_ROWS_CASE)
#undef GRIDSPH_ROWS_CASE
}

TEST(HalfStencil, MatchScalarReferenceFarFromOrigin) {
  all_dims<DoublePolicy>(7.0, 1e3);
  all_dims<GridPolicy>(7.0, 1e4);
  all_dims<GridFloatPolicy>(7.0, 1e4);
}

TEST(HalfStencil, MatchScalarReferenceGeneralGamma) {
  all_dims<SinglePolicy>(5.0, 0.0);
  all_dims<GridPolicy>(5.0, 0.0);
}

#pragma once
// Host-side structure-of-arrays storage of one run's particles in a policy's types. The CPU
// backend computes on it directly; the CUDA backend uses it as the staging copy of its device
// arrays (same layout), so initial conversion, snapshots and checkpoints are written once here.
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/grid_frame.hpp"
#include "core/particle_view.hpp"
#include "core/precision.hpp"
#include <fmt/format.h>

#include "sim/snapshot.hpp"
#include "sim/solver.hpp"
#include "sim/solver_setup.hpp"

namespace gridsph {

template <int D>
GridFrame<D> make_frame(const SolverSetup& s) {
  GridFrame<D> g;
  for (int d = 0; d < D; ++d) {
    g.origin[d] = s.grid_origin[d];
    g.n[d] = s.ncell[d];
  }
  g.cell_size = s.cell_size;
  g.inv_cell_size = 1.0 / s.cell_size;
  return g;
}

// "x, y, z" of a position, for messages.
template <int D>
std::string format_position(const Vec<D, double>& xd) {
  std::string where;
  for (int d = 0; d < D; ++d) where += fmt::format("{}{:.6g}", d ? ", " : "", xd[d]);
  return where;
}

template <class P, int D>
struct HostParticles {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;

  // fluid
  std::vector<Coord> x[D];
  std::vector<int32_t> cell[D];  // cell-relative policies only
  std::vector<Vel> v[D];
  std::vector<Real> a[D];
  std::vector<Real> rho, p, dtc;
  std::vector<int32_t> lin;
  std::vector<uint32_t> id;
  // boundary (fixed, sorted by cell once)
  std::vector<Coord> bx[D];
  std::vector<int32_t> bcell[D];
  std::vector<int32_t> blin;
  std::vector<uint32_t> bid;

  size_t nf() const { return id.size(); }
  size_t nb() const { return bid.size(); }

  void resize_fluid(size_t n) {
    for (int d = 0; d < D; ++d) {
      x[d].resize(n);
      if (P::cell_relative) cell[d].resize(n);
      v[d].resize(n);
      a[d].resize(n);
    }
    rho.resize(n);
    p.resize(n);
    dtc.resize(n);
    lin.resize(n);
    id.resize(n);
  }
  void resize_boundary(size_t n) {
    for (int d = 0; d < D; ++d) {
      bx[d].resize(n);
      if (P::cell_relative) bcell[d].resize(n);
    }
    blin.resize(n);
    bid.resize(n);
  }

  FluidView<P, D> fluid_view() {
    FluidView<P, D> f;
    f.n = int(nf());
    for (int d = 0; d < D; ++d) {
      f.x[d] = x[d].data();
      f.cell[d] = P::cell_relative ? cell[d].data() : nullptr;
      f.v[d] = v[d].data();
      f.a[d] = a[d].data();
    }
    f.rho = rho.data();
    f.p = p.data();
    f.dtc = dtc.data();
    f.lin = lin.data();
    f.id = id.data();
    return f;
  }
  BoundaryView<P, D> boundary_view() {
    BoundaryView<P, D> b;
    b.n = int(nb());
    for (int d = 0; d < D; ++d) {
      b.x[d] = bx[d].data();
      b.cell[d] = P::cell_relative ? bcell[d].data() : nullptr;
    }
    return b;
  }

  // Initial state from the setup: positions through the policy's from_double, velocities cast.
  void init(const SolverSetup& s, const GridFrame<D>& g) {
    const size_t n = s.n_fluid();
    resize_fluid(n);
    for (size_t i = 0; i < n; ++i) {
      Vec<D, double> xd;
      for (int d = 0; d < D; ++d) xd[d] = s.fluid_pos[i * D + d];
      auto pos = P::template from_double<D>(xd, g);
      P::template store<D>(fluid_view().x, fluid_view().cell, int(i), pos);
      for (int d = 0; d < D; ++d) {
        v[d][i] = s.fluid_vel.empty() ? Vel(0) : Vel(s.fluid_vel[i * D + d]);
        a[d][i] = Real(0);
      }
      rho[i] = Real(s.physics.rho0);
      p[i] = Real(0);
      dtc[i] = Real(0);
      id[i] = uint32_t(i);
    }
    const size_t m = s.n_boundary();
    resize_boundary(m);
    auto bv = boundary_view();
    for (size_t i = 0; i < m; ++i) {
      Vec<D, double> xd;
      for (int d = 0; d < D; ++d) xd[d] = s.boundary_pos[i * D + d];
      P::template store<D>(bv.x, bv.cell, int(i), P::template from_double<D>(xd, g));
      bid[i] = uint32_t(n + i);
    }
  }

  void fill_snapshot(Snapshot& out, const GridFrame<D>& g, double rho0) {
    const size_t n = nf(), m = nb();
    out.dim = D;
    out.n_fluid = n;
    out.n_boundary = m;
    out.pos.assign(3 * (n + m), 0.0);
    out.vel.assign(3 * (n + m), 0.0);
    out.rho.assign(n + m, rho0);
    out.p.assign(n + m, 0.0);
    out.id.resize(n + m);
    out.type.assign(n + m, 0);
    auto f = fluid_view();
    for (size_t i = 0; i < n; ++i) {
      const size_t k = id[i];
      const auto xd = P::to_double(P::template load<D>(f.x, f.cell, int(i)), g);
      for (int d = 0; d < D; ++d) {
        out.pos[3 * k + d] = xd[d];
        out.vel[3 * k + d] = double(v[d][i]);
      }
      out.rho[k] = double(rho[i]);
      out.p[k] = double(p[i]);
      out.id[k] = uint32_t(k);
    }
    auto b = boundary_view();
    for (size_t i = 0; i < m; ++i) {
      const size_t k = bid[i];
      const auto xd = P::to_double(P::template load<D>(b.x, b.cell, int(i)), g);
      for (int d = 0; d < D; ++d) out.pos[3 * k + d] = xd[d];
      out.id[k] = uint32_t(k);
      out.type[k] = 1;
    }
  }

  // Bins the fixed boundary particles and sorts them by cell, once per run, for every backend:
  // a stable counting sort, so the order is the unique stable one. Fills start (cell_count + 1
  // entries: cell c holds [start[c], start[c + 1])). A particle outside the domain throws.
  void sort_boundary(const GridFrame<D>& g, std::vector<int32_t>& start) {
    const size_t m = nb();
    const size_t ncells = size_t(g.cell_count());
    auto bv = boundary_view();
    blin.resize(m);
    for (size_t i = 0; i < m; ++i) {
      const auto pos = P::template load<D>(bv.x, bv.cell, int(i));
      const auto c = P::cell_of(pos, g);
      if (!g.inside(c))
        throw SolverError(fmt::format("boundary particle {} left the domain at ({})", bid[i],
                                      format_position<D>(P::to_double(pos, g))));
      blin[i] = g.linear(c);
    }
    start.assign(ncells + 1, 0);
    for (size_t i = 0; i < m; ++i) ++start[size_t(blin[i]) + 1];
    for (size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
    std::vector<int32_t> cursor(start.begin(), start.end() - 1), perm(m);
    for (size_t i = 0; i < m; ++i) perm[size_t(cursor[size_t(blin[i])]++)] = int32_t(i);
    auto permute = [&](auto& vec) {
      if (vec.empty()) return;
      std::remove_reference_t<decltype(vec)> out(vec.size());
      for (size_t k = 0; k < m; ++k) out[k] = vec[size_t(perm[k])];
      vec.swap(out);
    };
    for (int d = 0; d < D; ++d) {
      permute(bx[d]);
      permute(bcell[d]);
    }
    permute(blin);
    permute(bid);
  }

  // ---- exact state -------------------------------------------------------------------------
  template <class T>
  static void put(std::ostream& o, const std::vector<T>& vec) {
    const uint64_t n = vec.size();
    o.write(reinterpret_cast<const char*>(&n), sizeof n);
    o.write(reinterpret_cast<const char*>(vec.data()), std::streamsize(n * sizeof(T)));
  }
  template <class T>
  static void get(std::istream& in, std::vector<T>& vec) {
    uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    if (!in || n > (uint64_t(1) << 34)) throw std::runtime_error("checkpoint: corrupt array header");
    vec.resize(n);
    in.read(reinterpret_cast<char*>(vec.data()), std::streamsize(n * sizeof(T)));
    if (!in) throw std::runtime_error("checkpoint: truncated");
  }
  void save(std::ostream& o) const {
    for (int d = 0; d < D; ++d) {
      put(o, x[d]);
      put(o, cell[d]);
      put(o, v[d]);
      put(o, a[d]);
      put(o, bx[d]);
      put(o, bcell[d]);
    }
    put(o, rho);
    put(o, p);
    put(o, dtc);
    put(o, lin);
    put(o, id);
    put(o, blin);
    put(o, bid);
  }
  void load(std::istream& in) {
    const size_t n = nf(), m = nb();
    for (int d = 0; d < D; ++d) {
      get(in, x[d]);
      get(in, cell[d]);
      get(in, v[d]);
      get(in, a[d]);
      get(in, bx[d]);
      get(in, bcell[d]);
    }
    get(in, rho);
    get(in, p);
    get(in, dtc);
    get(in, lin);
    get(in, id);
    get(in, blin);
    get(in, bid);
    if (id.size() != n || bid.size() != m)
      throw std::runtime_error("checkpoint: particle counts differ from the case");
  }

  double bytes_per_particle(size_t cells) const {
    const double per_fluid = D * (sizeof(Coord) + (P::cell_relative ? 4 : 0) + sizeof(Vel) + sizeof(Real)) +
                             3 * sizeof(Real) + 4 + 4;
    const double per_boundary = D * (sizeof(Coord) + (P::cell_relative ? 4 : 0)) + 4 + 4;
    const double total = per_fluid * double(nf()) + per_boundary * double(nb()) + 8.0 * double(cells + 1);
    return total / double(nf() + nb());
  }
};

}  // namespace gridsph

#pragma once
// Host storage of one run's particles in a policy's own types: the CPU backend's live arrays and
// every other backend's staging copy, so that the initial conversion, snapshots, checkpoints and
// the boundary sort are written once, here. Laid out by the field list (particle_arrays.hpp).
#include <algorithm>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "core/grid_frame.hpp"
#include "core/particle_view.hpp"
#include "core/precision.hpp"
#include "model/snapshot.hpp"
#include "model/solver.hpp"
#include "model/solver_setup.hpp"
#include "particles/host_packing.hpp"
#include "particles/particle_arrays.hpp"

namespace gridsph {

template <int D>
GridFrame<D> make_frame(const SolverSetup& s) {
  GridFrame<D> g;
  for (int d = 0; d < D; ++d) {
    g.origin[d] = s.grid_origin[d];
    g.n[d] = s.ncell[d];
    g.lo[d] = s.cell_lo[d];
    g.period[d] = s.period[d];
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
  using Fluid = FluidArrays<P, D, HostVector>;
  using Boundary = BoundaryArrays<P, D, HostVector>;

  Fluid f;
  Boundary b;  // fixed, sorted by cell once
  // Fluid particles at the start (ids 0 .. n-1; boundary ids follow). Removed particles leave
  // gaps in the ids, so this is not nf().
  size_t n_fluid_initial = 0;
  bool walls_have_state = false;  // dynamic walls: their rho and p are written to snapshots

  size_t nf() const { return f.size(); }
  size_t nb() const { return b.size(); }
  FluidView<P, D> fluid_view() const { return f.view(); }
  BoundaryView<P, D> boundary_view() const { return b.view(); }

  // Initial state from the setup: positions through the policy's from_double, velocities cast,
  // ids in input order (fluid 0 .. n-1, boundary n .. n+m-1).
  void init(const SolverSetup& s, const GridFrame<D>& g) {
    const size_t n = s.n_fluid(), m = s.n_boundary();
    n_fluid_initial = s.n_fluid_total > 0 ? s.n_fluid_total : n;
    resize_fields(f, n);
    (void)m;
    const auto fv = fluid_view();
    for (size_t i = 0; i < n; ++i) {
      Vec<D, double> xd;
      for (int d = 0; d < D; ++d) xd[d] = s.fluid_pos[i * D + d];
      P::template store<D>(fv.x, fv.cell, int(i), P::template from_double<D>(xd, g));
      for (int d = 0; d < D; ++d) {
        fv.v[d][i] = s.fluid_vel.empty() ? Vel(0) : Vel(s.fluid_vel[i * D + d]);
        fv.a[d][i] = Real(0);
      }
      fv.rho[i] = s.fluid_rho.empty() ? Real(s.physics.rho0) : Real(s.fluid_rho[i]);  // continuity: hydrostatic
      fv.p[i] = Real(0);
      fv.dtc[i] = Real(0);
      fv.lin[i] = 0;
      fv.id[i] = s.fluid_id.empty() ? uint32_t(i) : s.fluid_id[i];
      fv.ghost[i] = 0;
    }
    init_boundary(s, g);
  }
  // The boundary particles of the setup (a decomposed run's new block gets its share this way).
  void init_boundary(const SolverSetup& s, const GridFrame<D>& g) {
    const size_t n = s.n_fluid_total > 0 ? s.n_fluid_total : s.n_fluid(), m = s.n_boundary();
    resize_fields(b, m);
    const auto bv = boundary_view();
    for (size_t i = 0; i < m; ++i) {
      Vec<D, double> xd;
      for (int d = 0; d < D; ++d) xd[d] = s.boundary_pos[i * D + d];
      P::template store<D>(bv.x, bv.cell, int(i), P::template from_double<D>(xd, g));
      bv.lin[i] = 0;
      bv.id[i] = s.boundary_id.empty() ? uint32_t(n + i) : s.boundary_id[i];
      bv.rho[i] = Real(s.physics.rho0);  // dynamic walls: set from the fluid at the first evaluation
      bv.p[i] = Real(0);
      for (int d = 0; d < D; ++d) {
        bv.normal[d][i] = s.boundary_normal.empty() ? Real(0) : Real(s.boundary_normal[i * D + d]);
        bv.v[d][i] = Vel(0);
      }
    }
    walls_have_state = s.physics.walls != WallKind::repulsive;
    add_periodic_images(g);
  }

  // A frame with periodic axes: the boundary particles in its cells, each followed by those of
  // its images (moved by the period on one periodic axis or more, P::shift) that fall in them, so
  // that the halo cell beyond one end of a periodic axis holds the walls of the other end. An
  // image keeps its original's id and state: a snapshot and a checkpoint take only the owned
  // cells, where no image lies. Nothing happens without a periodic axis.
  void add_periodic_images(const GridFrame<D>& g) {
    bool periodic = false;
    for (int d = 0; d < D; ++d) periodic = periodic || g.period[d] > 0;
    if (!periodic) return;
    const auto bv = boundary_view();
    std::vector<int32_t> from;
    std::vector<typename P::template Pos<D>> at;
    int combos = 1;
    for (int d = 0; d < D; ++d) combos *= 3;
    for (int i = 0; i < bv.n; ++i) {
      const auto base = P::template load<D>(bv.x, bv.cell, i);
      for (int k = 0, ok = 1; k < combos; ++k, ok = 1) {
        auto pos = base;
        for (int d = 0, r = k; d < D; ++d, r /= 3) {
          const int s = r % 3 - 1;  // -1, 0, +1 periods (k = (combos - 1) / 2: the original)
          if (s && !g.period[d]) ok = 0;
          if (s && ok) P::shift(pos, d, s * g.period[d], g);
        }
        if (ok && g.inside(P::cell_of(pos, g))) {
          from.push_back(i);
          at.push_back(pos);
        }
      }
    }
    compact_host(b, from);
    const auto nv = boundary_view();
    for (size_t k = 0; k < at.size(); ++k) P::template store<D>(nv.x, nv.cell, int(k), at[k]);
  }

  // A fluid particle's position with its periodic axes brought back into the domain's cells
  // (between its drift and the next exchange, an own particle may lie in a halo cell).
  static typename P::template Pos<D> wrapped(typename P::template Pos<D> pos, const GridFrame<D>& g) {
    for (int d = 0; d < D; ++d) {
      if (!g.period[d]) continue;
      const int32_t c = P::cell_of(pos, g)[d];
      if (c < 0) P::shift(pos, d, g.period[d], g);
      if (c >= g.period[d]) P::shift(pos, d, -g.period[d], g);
    }
    return pos;
  }
  // Every fluid particle wrapped so (a loaded checkpoint, before each process keeps its own).
  void wrap_fluid(const GridFrame<D>& g) {
    const auto fv = fluid_view();
    for (int i = 0; i < fv.n; ++i)
      P::template store<D>(fv.x, fv.cell, i, wrapped(P::template load<D>(fv.x, fv.cell, i), g));
  }

  // The particles this process owns (all of them in a single process): fluid, then boundary
  // (those in the owned cells), each in id order. Fluid ids may have gaps where particles were
  // removed or live elsewhere: a counting pass over the ids orders them when they are dense, a sort otherwise.
  void fill_snapshot(Snapshot& out, const GridFrame<D>& g, double rho0, const CellBox<D>& own) const {
    const auto fv = fluid_view();
    const auto bv = boundary_view();
    std::vector<int32_t> fluid, boundary;
    for (int i = 0; i < fv.n; ++i)
      if (!fv.ghost[i]) fluid.push_back(i);
    for (int i = 0; i < bv.n; ++i)
      if (own.contains(P::cell_of(P::template load<D>(bv.x, bv.cell, i), g))) boundary.push_back(i);
    order_by_id(fluid, fv.id);
    order_by_id(boundary, bv.id);
    const size_t n = fluid.size(), m = boundary.size(), all = n + m;
    out.dim = D;
    out.n_fluid = n;
    out.n_boundary = m;
    out.pos.assign(3 * all, 0.0);
    out.vel.assign(3 * all, 0.0);
    out.rho.assign(all, rho0);
    out.p.assign(all, 0.0);
    out.id.resize(all);
    out.type.assign(all, 0);
    if constexpr (P::cell_relative) {
      out.cell.assign(3 * all, 0);
      out.offset.assign(3 * all, 0.0f);
      for (int d = 0; d < D; ++d) out.grid_origin[d] = g.origin[d];
      out.cell_size = g.cell_size;
    } else {
      out.cell.clear();
      out.offset.clear();
    }
    auto put_exact = [&](size_t k, const typename P::template Pos<D>& pos) {
      if constexpr (P::cell_relative) {
        for (int d = 0; d < D; ++d) out.cell[3 * k + d] = pos.c[d], out.offset[3 * k + d] = pos.o[d];
      }
    };
    // own particles inside the domain on a periodic axis
    auto put_fluid = [&](size_t k, int32_t i) {
      const auto pos = wrapped(P::template load<D>(fv.x, fv.cell, i), g);
      put_exact(k, pos);
      const auto xd = P::to_double(pos, g);
      for (int d = 0; d < D; ++d) {
        out.pos[3 * k + d] = xd[d];
        out.vel[3 * k + d] = double(fv.v[d][i]);
      }
      out.rho[k] = double(fv.rho[i]);
      out.p[k] = double(fv.p[i]);
      out.id[k] = fv.id[i];
    };
    for (size_t k = 0; k < n; ++k) put_fluid(k, fluid[k]);
    for (size_t k = 0; k < m; ++k) {
      const int32_t i = boundary[k];
      const auto pos = P::template load<D>(bv.x, bv.cell, i);
      put_exact(n + k, pos);
      const auto xd = P::to_double(pos, g);
      for (int d = 0; d < D; ++d) out.pos[3 * (n + k) + d] = xd[d];
      if (walls_have_state) {  // else rho0 and 0, as the paper's walls have always been written
        out.rho[n + k] = double(bv.rho[i]);
        out.p[n + k] = double(bv.p[i]);
        for (int d = 0; d < D; ++d) out.vel[3 * (n + k) + d] = double(bv.v[d][i]);
      }
      out.id[n + k] = bv.id[i];
      out.type[n + k] = 1;
    }
  }

  // Orders indices by their particle's id: a counting pass when the ids are dense (the usual
  // single-process case), a sort when they are sparse (one process's share of a decomposed run).
  void order_by_id(std::vector<int32_t>& idx, const uint32_t* id) const {
    if (idx.empty()) return;
    uint32_t lo = id[idx[0]], hi = lo;
    for (int32_t i : idx) lo = std::min(lo, id[i]), hi = std::max(hi, id[i]);
    const size_t span = size_t(hi - lo) + 1;
    if (span <= 4 * idx.size()) {
      std::vector<int32_t> at(span, -1);
      for (int32_t i : idx) at[id[i] - lo] = i;
      size_t k = 0;
      for (int32_t i : at)
        if (i >= 0) idx[k++] = i;
    } else {
      std::sort(idx.begin(), idx.end(), [id](int32_t a, int32_t b) { return id[a] < id[b]; });
    }
  }

  // The fluid particle at index i as a LostParticle (absolute position in double).
  LostParticle lost_particle(int i, const GridFrame<D>& g, LostParticle::Reason why) const {
    const auto fv = fluid_view();
    LostParticle lp;
    lp.id = fv.id[i];
    lp.reason = why;
    const auto xd = P::to_double(P::template load<D>(fv.x, fv.cell, i), g);
    for (int d = 0; d < D; ++d) {
      lp.pos[d] = xd[d];
      lp.vel[d] = double(fv.v[d][i]);
    }
    lp.rho = double(fv.rho[i]);
    return lp;
  }

  // Bins the fixed boundary particles and sorts them by cell, once per run, for every backend:
  // a stable counting sort, so the order is the unique stable one. Fills start (cell_count + 1
  // entries: cell c holds [start[c], start[c + 1])). A particle outside the domain throws.
  // drop_outside (a process of a decomposed run): a particle outside this block's cells (the
  // policy's rounding can put one at the block's edge a cell further than its share said) is not
  // kept, instead of being an error.
  void sort_boundary(const GridFrame<D>& g, std::vector<int32_t>& start, bool drop_outside = false) {
    const size_t ncells = size_t(g.cell_count());
    if (drop_outside) {
      std::vector<int32_t> keep;
      const auto bv = boundary_view();
      for (int i = 0; i < bv.n; ++i)
        if (g.inside(P::cell_of(P::template load<D>(bv.x, bv.cell, i), g))) keep.push_back(i);
      if (keep.size() != nb()) compact_host(b, keep);
    }
    const size_t m = nb();
    const auto bv = boundary_view();
    for (size_t i = 0; i < m; ++i) {
      const auto pos = P::template load<D>(bv.x, bv.cell, int(i));
      const auto c = P::cell_of(pos, g);
      if (!g.inside(c))
        throw SolverError(fmt::format("boundary particle {} left the domain at ({})", bv.id[i],
                                      format_position<D>(P::to_double(pos, g))));
      bv.lin[i] = g.linear(c);
    }
    start.assign(ncells + 1, 0);
    for (size_t i = 0; i < m; ++i) ++start[size_t(bv.lin[i]) + 1];
    for (size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
    std::vector<int32_t> cursor(start.begin(), start.end() - 1), perm(m);
    for (size_t i = 0; i < m; ++i) perm[size_t(cursor[size_t(bv.lin[i])]++)] = int32_t(i);
    Boundary sorted;
    resize_fields(sorted, m);
    Boundary::visit(
        [&](auto, auto& dst, auto& src) {
          for (size_t k = 0; k < m; ++k) dst[k] = src[size_t(perm[k])];
        },
        sorted, b);
    b = std::move(sorted);
  }

  // ---- exact state: every saved field of the list, each as its length, its element size and its
  // raw values (self-describing, so the states of the processes of a decomposed run can be merged
  // into one, checkpoint_file.cpp) ----------------------------------------------------------
  template <class T>
  static void put(std::ostream& o, const std::vector<T>& vec, const std::vector<int32_t>* keep) {
    const uint64_t n = keep ? keep->size() : vec.size();
    const uint32_t size = sizeof(T);
    o.write(reinterpret_cast<const char*>(&n), sizeof n);
    o.write(reinterpret_cast<const char*>(&size), sizeof size);
    if (!keep) {
      o.write(reinterpret_cast<const char*>(vec.data()), std::streamsize(n * sizeof(T)));
      return;
    }
    for (int32_t i : *keep) o.write(reinterpret_cast<const char*>(&vec[size_t(i)]), sizeof(T));
  }
  template <class T>
  static void get(std::istream& in, std::vector<T>& vec, const char* name) {
    uint64_t n = 0;
    uint32_t size = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    in.read(reinterpret_cast<char*>(&size), sizeof size);
    if (!in || n > (uint64_t(1) << 34))
      throw std::runtime_error(fmt::format("checkpoint: corrupt length of the array '{}'", name));
    if (size != sizeof(T))
      throw std::runtime_error(fmt::format("checkpoint: the array '{}' holds {}-byte values where this precision "
                                           "mode stores {}-byte ones", name, size, sizeof(T)));
    vec.resize(n);
    in.read(reinterpret_cast<char*>(vec.data()), std::streamsize(n * sizeof(T)));
    if (!in) throw std::runtime_error(fmt::format("checkpoint: truncated in the array '{}'", name));
  }
  // Every saved field; keep_fluid / keep_boundary (when given) restrict them to those particles.
  void save(std::ostream& o, const std::vector<int32_t>* keep_fluid = nullptr,
            const std::vector<int32_t>* keep_boundary = nullptr) const {
    Fluid::visit(
        [&](auto tag, const auto& vec) {
          if (tag.flags & kSaved) put(o, vec, keep_fluid);
        },
        f);
    Boundary::visit(
        [&](auto tag, const auto& vec) {
          if (tag.flags & kSaved) put(o, vec, keep_boundary);
        },
        b);
  }
  // Reads what save wrote (of one process, or merged from several) in place of the particles:
  // every array of a set the same length, each fluid id below n_fluid_initial and present once.
  // The caller checks the counts against the case.
  void load(std::istream& in) {
    Fluid lf;
    Boundary lb;
    auto get_saved = [&in](auto tag, auto& vec) {
      if (tag.flags & kSaved) get(in, vec, tag.name);
    };
    Fluid::visit(get_saved, lf);
    Boundary::visit(get_saved, lb);
    size_t bad_n = 0;
    auto check = [&bad_n](size_t want) {
      return [&bad_n, want](auto tag, const auto& vec) {
        if ((tag.flags & kSaved) && vec.size() != want) ++bad_n;
      };
    };
    const size_t n = lf.id.size(), m = lb.id.size();
    Fluid::visit(check(n), lf);
    Boundary::visit(check(m), lb);
    if (bad_n || n > n_fluid_initial)
      throw std::runtime_error(fmt::format(
          "checkpoint: its arrays do not hold at most the case's {} fluid particles consistently in this "
          "precision mode ({} fluid, {} arrays of the wrong length)", n_fluid_initial, n, bad_n));
    std::vector<char> seen(n_fluid_initial, 0);
    for (uint32_t id : lf.id)
      if (id >= n_fluid_initial || seen[id]++)
        throw std::runtime_error(fmt::format("checkpoint: fluid particle id {} is out of range or repeated", id));
    resize_fields(lf, n);  // fields that are not saved (the ghost flag; a wall's pressure): fresh
    resize_fields(lb, m);
    f = std::move(lf);
    b = std::move(lb);
  }

  // Bytes of the stored fields per particle, with the two cell tables spread over all particles.
  double bytes_per_particle(size_t cells) const {
    const double total = Fluid::bytes_per_particle() * double(nf()) + Boundary::bytes_per_particle() * double(nb()) +
                         8.0 * double(cells + 1);
    return total / double(nf() + nb());
  }
};

}  // namespace gridsph

#pragma once
// SolverBase<P, D>: what every backend's solver shares, written once (model: HOOMD-blue's
// PotentialPair, whose GPU subclass overrides only the compute). It owns the run's constants, the
// cell grid, the host copy of the particles (HostParticles: the CPU backend's live storage, the
// other backends' staging copy), the boundary's cell table, the phase clock, and it implements the
// Solver interface: the order of a step (Fig. 1), snapshots, checkpoints, failure reports and byte
// counts. A backend supplies only the sort, density, forces and integration of a step, the
// transfers between its own arrays and the host copy, and the bytes it holds beyond them.
#include <cmath>
#include <algorithm>
#include <array>
#include <cstring>
#include <string_view>
#include <type_traits>
#include <istream>
#include <limits>
#include <stdexcept>
#include <utility>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/constants.hpp"
#include "core/grid_frame.hpp"
#include "core/particle_bin.hpp"
#include "core/precision.hpp"
#include "model/solver.hpp"
#include "particles/halo_store.hpp"
#include "particles/host_packing.hpp"
#include "particles/host_particles.hpp"
#include "particles/particle_exchange.hpp"
#include "particles/periodic_exchange.hpp"
#include "particles/phase_clock.hpp"

namespace gridsph {

template <class P, int D>
class SolverBase : public Solver, public HaloStore {
 public:
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;

  SolverBase(const SolverSetup& s, std::unique_ptr<PhaseClock> clock)
      : g_(make_frame<D>(s)),
        k_(Constants<Real, D>::make(s.physics)),
        rho0_(s.physics.rho0),
        ncells_(int(g_.cell_count())),
        own_(owned_box(s)),
        decomposed_(s.n_fluid_total > 0),
        clock_(std::move(clock)),
        rho_min_(Real(s.physics.rho_min)),
        rho_max_(s.physics.rho_max < double(std::numeric_limits<Real>::max()) ? Real(s.physics.rho_max)
                                                                              : std::numeric_limits<Real>::max()) {
    hp_.init(s, g_);
    hp_.sort_boundary(g_, bstart_, decomposed_);  // boundary particles never move: sorted once
    find_wall_images();
  }

  std::string precision() const final { return P::name; }
  int dim() const final { return D; }
  size_t n_fluid() const final { return hp_.nf() - ghosts_; }  // own particles (not ghosts)
  size_t n_boundary() const final { return hp_.nb(); }

  // NNPS, density (6), EOS (14), kick (1/2), momentum (7) and external forces. In a decomposed
  // run the exchange brings the neighbours' particles before the sort and refreshes them after
  // the density pass; the time step and the non-finite count are reduced over all processes.
  double begin_step(double dt_prev) final {
    clock_->start();
    return double(k_.courant) * evaluate(dt_prev).dt_min;
  }

  // A decomposed run's exchange (src/mpi); null: a single process (which makes its own when its
  // frame has a periodic axis: particles/periodic_exchange.hpp).
  void attach_exchange(ParticleExchange* e) override { exchange_ = e; }
  // Kick (2/2) and drift.
  void end_step(double dt) final {
    clock_->start();
    integrate(dt);
    clock_->mark(Phase::integrate);
  }

  void snapshot(Snapshot& out) const final {
    pull(kSnapshot);
    hp_.fill_snapshot(out, g_, rho0_, own_);
  }
  // This process's own particles (in a decomposed run, the states of all processes are merged
  // into one checkpoint by the run loop: checkpoint_file.cpp).
  void save_state(std::ostream& out) const final {
    pull(kSaved | kSnapshot);
    if (!decomposed()) {
      hp_.save(out);
      save_extra(out, ExtraRows{});
      return;
    }
    std::vector<int32_t> fluid, boundary;
    const auto fv = hp_.fluid_view();
    const auto bv = hp_.boundary_view();
    for (int i = 0; i < fv.n; ++i)
      if (!fv.ghost[i]) fluid.push_back(i);
    for (int i = 0; i < bv.n; ++i)
      if (own_.contains(P::cell_of(P::template load<D>(bv.x, bv.cell, i), g_))) boundary.push_back(i);
    hp_.save(out, &fluid, &boundary);
    save_extra(out, ExtraRows{&fluid, 0});
  }
  // A saved state, of this process or merged from a decomposed run of any process count: a
  // decomposed process keeps the fluid particles in its own cells and the boundary particles in
  // the cells it holds. The boundary must be the case's (the same particles this process started
  // with).
  void load_state(std::istream& in) final {
    const size_t nb_case = hp_.nb();
    hp_.load(in);
    ghosts_ = 0;
    std::vector<int32_t> fluid, boundary;
    ExtraRows rows{nullptr, hp_.nf()};
    if (decomposed()) {
      hp_.wrap_fluid(g_);  // a particle saved beyond the end of a periodic axis belongs at the other
      const auto fv = hp_.fluid_view();
      const auto bv = hp_.boundary_view();
      for (int i = 0; i < fv.n; ++i)
        if (own_.contains(P::cell_of(P::template load<D>(fv.x, fv.cell, i), g_))) fluid.push_back(i);
      compact_host(hp_.f, fluid);
      rows.keep = &fluid;
      if (periodic()) {
        hp_.add_periodic_images(g_);  // the saved walls are the owned ones: this block's and their images
      } else {
        for (int i = 0; i < bv.n; ++i)
          if (g_.inside(P::cell_of(P::template load<D>(bv.x, bv.cell, i), g_))) boundary.push_back(i);
        compact_host(hp_.b, boundary);
      }
    }
    if (hp_.nb() != nb_case)
      throw std::runtime_error(fmt::format("checkpoint: {} boundary particles where the case has {}", hp_.nb(), nb_case));
    hp_.sort_boundary(g_, bstart_, decomposed_);
    find_wall_images();
    push();
    load_extra(in, rows);
  }

  // A decomposed run moved this process's block: the new cells, the boundary particles in them.
  void regrid(const SolverSetup& local) final {
    pull(kSaved);                        // a device's walls' density (dynamic walls) to the host arrays
    const auto kept = wall_densities();  // in the old frame
    g_ = make_frame<D>(local);
    ncells_ = int(g_.cell_count());
    own_ = owned_box(local);
    hp_.init_boundary(local, g_);
    hp_.sort_boundary(g_, bstart_, true);
    find_wall_images();
    restore_wall_densities(kept);
    regridded();
  }

  std::vector<LostParticle> take_lost() final { return std::exchange(lost_, {}); }

  PhaseTimes times() const final { return clock_->totals(); }
  void reset_times() final { clock_->reset(); }
  double bytes_per_particle() const final {
    return hp_.bytes_per_particle(size_t(ncells_)) + scratch_bytes() / double(hp_.nf() + hp_.nb());
  }

 protected:
  // The search, the density pass (with the first half kick of dt_prev) and the force pass, with a
  // decomposed run's exchange between them: what begin_step does, and what the symplectic
  // step's second evaluation at the half-step positions does again (then the predicted
  // particles migrate with their step's start values, and the ghosts are made of them).
  ForceSummary evaluate(double dt_prev) {
    if (!exchange_ && periodic()) {  // a single process: its own neighbour across the wraps
      int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, period[3] = {0, 0, 0};
      for (int d = 0; d < D; ++d) lo[d] = own_.lo[d], hi[d] = own_.hi[d], period[d] = g_.period[d];
      periodic_exchange_ = std::make_unique<PeriodicExchange>(D, lo, hi, period);
      exchange_ = periodic_exchange_.get();
    }
    if (exchange_) exchange_->exchange_particles(*this);
    sort();
    if (exchange_) exchange_->after_sort(*this);
    clock_->mark(Phase::search);
    density(dt_prev);
    if (exchange_) exchange_->refresh_ghosts(*this);
    clock_->mark(Phase::density);
    ForceSummary r = forces();
    if (exchange_) exchange_->reduce(r);
    clock_->mark(Phase::forces);
    if (r.non_finite) report_non_finite();
    return r;
  }

  // ---- the backend's parts --------------------------------------------------------------------
  // Bins the fluid particles by cell (core/particle_bin.hpp) and reorders them by (cell, id);
  // removes those of the last bin (record_lost with their indices before the reorder).
  virtual void sort() = 0;
  // Summation density, EOS, and the first half kick with dt_prev (none when dt_prev is 0).
  virtual void density(double dt_prev) = 0;
  // Momentum equation, wall force, gravity, per-particle time-step bound.
  virtual ForceSummary forces() = 0;
  // Second half kick and drift with dt.
  virtual void integrate(double dt) = 0;
  // hp_ <- the backend's arrays: the fluid fields with any of the flags (a CPU backend, whose live
  // arrays are hp_, does nothing).
  virtual void pull(unsigned flags) const = 0;
  // The backend's arrays <- hp_, every field (after a checkpoint was loaded into hp_).
  virtual void push() = 0;
  // Bytes the backend holds beyond hp_'s layout (scratch, shadow copies, library temporaries).
  virtual double scratch_bytes() const = 0;
  // After regrid: the cell tables and the boundary particles on the backend's side.
  virtual void regridded() = 0;
  // State beyond the field list (leapfrog's last drho/dt with a continuity density, the Verlet
  // scheme's previous-step velocity and density), in the fluid particles' order, as arrays of the
  // checkpoint's own layout after hp_'s; none by default, so a checkpoint of the paper's scheme is
  // what it always was. A decomposed process writes its own particles' rows (the merged checkpoint
  // then holds every particle's, in the order of the merged field arrays) and reads back the rows
  // of the particles it keeps.
  struct ExtraRows {
    const std::vector<int32_t>* keep = nullptr;  // null: every particle's row, in order
    size_t saved = 0;                            // on reading: the rows each array holds
  };
  virtual void save_extra(std::ostream&, const ExtraRows&) const {}
  virtual void load_extra(std::istream&, const ExtraRows&) {}
  // Writes one array of that layout (count, value size, values): data[0 .. n), or data[keep[k]].
  template <class T>
  static void put_array(std::ostream& o, const T* data, size_t n, const ExtraRows& rows) {
    std::vector<T> picked;
    if (rows.keep) {
      picked.reserve(rows.keep->size());
      for (int32_t i : *rows.keep) picked.push_back(data[i]);
      data = picked.data();
      n = picked.size();
    }
    const uint64_t count = n;
    const uint32_t size = sizeof(T);
    o.write(reinterpret_cast<const char*>(&count), sizeof count);
    o.write(reinterpret_cast<const char*>(&size), sizeof size);
    o.write(reinterpret_cast<const char*>(data), std::streamsize(n * sizeof(T)));
  }
  // Reads one array of rows.saved values into v (the kept rows only).
  template <class T>
  static void get_array(std::istream& in, std::vector<T>& v, const ExtraRows& rows, const char* name) {
    read_array(in, v, name, rows.saved);
    if (!rows.keep) return;
    std::vector<T> kept;
    kept.reserve(rows.keep->size());
    for (int32_t i : *rows.keep) kept.push_back(v[size_t(i)]);
    v.swap(kept);
  }
  // A count every process wrote alike (a merged checkpoint holds one per process, all equal).
  static uint64_t get_count(std::istream& in, const char* name) {
    std::vector<uint64_t> v;
    read_array(in, v, name, 0);
    if (v.empty() || std::any_of(v.begin(), v.end(), [&](uint64_t c) { return c != v[0]; }))
      throw std::runtime_error(fmt::format("checkpoint: the count '{}' is missing or differs between processes", name));
    return v[0];
  }
  // want 0: any length.
  template <class T>
  static void read_array(std::istream& in, std::vector<T>& v, const char* name, size_t want) {
    uint64_t count = 0;
    uint32_t size = 0;
    in.read(reinterpret_cast<char*>(&count), sizeof count);
    in.read(reinterpret_cast<char*>(&size), sizeof size);
    if (!in || (want && count != want) || size != sizeof(T) || count > (uint64_t(1) << 40))
      throw std::runtime_error(fmt::format("checkpoint: the array '{}' is missing or has the wrong length", name));
    v.resize(size_t(count));
    in.read(reinterpret_cast<char*>(v.data()), std::streamsize(count * sizeof(T)));
    if (!in) throw std::runtime_error(fmt::format("checkpoint: the array '{}' is truncated", name));
  }

  // Pairs (image, original) of the boundary particles in a halo cell beyond the end of a periodic
  // axis and the owned particle they are the image of (the same id), in image order: dynamic walls
  // copy the original's state to them (copy_wall_state). Empty without a periodic axis.
  // ---- HaloStore: dynamic walls next to a cut (their state: the backend's pack_walls) ---------
  // The walls whose cell on `axis` is `layer`, by their cells (from the last axis) and ids:
  // positions and ids are the host arrays' on every backend (walls never move).
  void select_walls(int axis, int layer, ParticleSelection& sel) const override {
    const auto w = hp_.boundary_view();
    std::vector<std::pair<std::array<int32_t, D + 1>, int32_t>> keys;
    for (int b = 0; b < w.n; ++b) {
      const auto c = P::cell_of(P::template load<D>(w.x, w.cell, b), g_);
      if (c[axis] != layer) continue;
      std::array<int32_t, D + 1> key{};
      for (int d = 0; d < D; ++d) key[size_t(d)] = c[D - 1 - d];
      key[D] = int32_t(w.id[b]);  // an image and its original share an id, never a cell
      keys.push_back({key, b});
    }
    std::sort(keys.begin(), keys.end());
    sel.index.resize(keys.size());
    for (size_t k = 0; k < keys.size(); ++k) sel.index[k] = keys[k].second;
  }
  // A wall-state message: the selected walls' ids, then 3 + D blocks of as many doubles
  // (density, pressure, drho/dt, velocity by component) that the backend gathered.
  static constexpr size_t kWallValues = 3 + D;
  void wall_message(const ParticleSelection& sel, const std::vector<double>& values, PackedParticles& out) const {
    const auto w = hp_.boundary_view();
    const size_t n = sel.index.size();
    out.flags = 0;
    out.count = n;
    out.bytes.resize(n * sizeof(uint32_t) + values.size() * sizeof(double));
    for (size_t k = 0; k < n; ++k) std::memcpy(out.bytes.data() + k * sizeof(uint32_t), &w.id[sel.index[k]], sizeof(uint32_t));
    if (!values.empty()) std::memcpy(out.bytes.data() + n * sizeof(uint32_t), values.data(), values.size() * sizeof(double));
  }
  // The values of a received message, after checking that it holds the selected walls.
  std::vector<double> wall_message_values(const ParticleSelection& sel, const PackedParticles& in) const {
    const auto w = hp_.boundary_view();
    const size_t n = sel.index.size();
    if (in.count != n || in.bytes.size() != n * (sizeof(uint32_t) + kWallValues * sizeof(double)))
      throw std::runtime_error("halo exchange: a neighbour sent the state of another number of walls than this "
                               "process holds next to the cut");
    for (size_t k = 0; k < n; ++k) {
      uint32_t id;
      std::memcpy(&id, in.bytes.data() + k * sizeof(uint32_t), sizeof id);
      if (id != w.id[sel.index[k]])
        throw std::runtime_error("halo exchange: a neighbour's walls next to the cut are not this process's (their "
                                 "ids differ)");
    }
    std::vector<double> values(n * kWallValues);
    if (n) std::memcpy(values.data(), in.bytes.data() + n * sizeof(uint32_t), values.size() * sizeof(double));
    return values;
  }

  // The walls' density by (global cell, id) (an image shares its original's id, never its
  // cell). A regrid (a moved cut) rebuilds the walls from the case, but dbc integrates their
  // density: a wall held before keeps it. One that comes in is a halo wall (a cut moves by at
  // most the halo), whose state its owner sends at the next wall pass (LayerExchange::refresh_walls),
  // before anything reads it; the walls the process owns now it held before, their state its own
  // or its owner's.
  using WallKey = std::array<int64_t, 4>;
  std::vector<std::pair<WallKey, Real>> wall_densities() const {
    const auto bv = hp_.boundary_view();
    std::vector<std::pair<WallKey, Real>> out(size_t(bv.n));
    for (int i = 0; i < bv.n; ++i) {
      const auto c = P::cell_of(P::template load<D>(bv.x, bv.cell, i), g_);
      WallKey k{0, 0, 0, int64_t(bv.id[i])};
      for (int d = 0; d < D; ++d) k[size_t(d)] = c[d];
      out[size_t(i)] = {k, bv.rho[i]};
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }
  void restore_wall_densities(const std::vector<std::pair<WallKey, Real>>& kept) {
    const auto bv = hp_.boundary_view();
    for (int i = 0; i < bv.n; ++i) {
      const auto c = P::cell_of(P::template load<D>(bv.x, bv.cell, i), g_);
      WallKey k{0, 0, 0, int64_t(bv.id[i])};
      for (int d = 0; d < D; ++d) k[size_t(d)] = c[d];
      const auto at = std::lower_bound(kept.begin(), kept.end(), k,
                                       [](const auto& e, const WallKey& key) { return e.first < key; });
      if (at != kept.end() && at->first == k) bv.rho[i] = at->second;
    }
  }

  void find_wall_images() {
    wall_images_.clear();
    if (!periodic()) return;
    const auto bv = hp_.boundary_view();
    std::vector<int32_t> owned_at;  // id - lowest id -> index of the owned particle
    uint32_t lo = ~0u, hi = 0;
    for (int i = 0; i < bv.n; ++i) lo = std::min(lo, bv.id[i]), hi = std::max(hi, bv.id[i]);
    if (bv.n == 0) return;
    owned_at.assign(size_t(hi - lo) + 1, -1);
    auto owned = [&](int i) { return own_.contains(P::cell_of(P::template load<D>(bv.x, bv.cell, i), g_)); };
    for (int i = 0; i < bv.n; ++i)
      if (owned(i)) owned_at[bv.id[i] - lo] = i;
    for (int i = 0; i < bv.n; ++i) {
      if (owned(i)) continue;
      const int32_t o = owned_at[bv.id[i] - lo];
      if (o >= 0) wall_images_.push_back(i), wall_images_.push_back(o);  // else another process's
    }
  }

  // A process of a decomposed run: its cells are not all there is. (A single process with a
  // periodic axis is one: its halo holds the images.)
  bool decomposed() const { return decomposed_; }
  bool periodic() const {
    for (int d = 0; d < D; ++d)
      if (g_.period[d]) return true;
    return false;
  }

  // HaloStore: the packed particles' positions (the fields x and cell, the list's first) moved by
  // `cells` on `axis`, in this policy's own way. One implementation for every backend: whatever
  // packs them, the bytes are laid out by the field list in the policy's types.
  void shift(PackedParticles& p, int axis, int cells) const final {
    using Fluid = typename HostParticles<P, D>::Fluid;
    Coord* x[D] = {};
    int32_t* cell[D] = {};
    size_t at = 0;
    static const Fluid layout;  // empty: its visit gives the fields' order and types
    Fluid::visit(
        [&](auto tag, const auto& vec) {
          if (!(tag.flags & p.flags)) return;
          using T = typename std::decay_t<decltype(vec)>::value_type;
          const int d = tag.axis;
          if constexpr (std::is_same_v<T, Coord>)
            if (d >= 0 && d < D && std::string_view(tag.name) == "x") x[d] = reinterpret_cast<Coord*>(p.bytes.data() + at);
          if constexpr (std::is_same_v<T, int32_t>)
            if (d >= 0 && d < D && std::string_view(tag.name) == "cell")
              cell[d] = reinterpret_cast<int32_t*>(p.bytes.data() + at);
          at += p.count * sizeof(T);
        },
        layout);
    for (int d = 0; d < D; ++d)
      if (!x[d] || (P::cell_relative && !cell[d])) throw std::logic_error("shift: particles packed without their positions");
    for (size_t k = 0; k < p.count; ++k) {
      typename P::template Pos<D> pos;
      Coord xs[D];
      int32_t cs[D] = {};
      for (int d = 0; d < D; ++d) {
        std::memcpy(&xs[d], x[d] + k, sizeof(Coord));
        if (P::cell_relative) std::memcpy(&cs[d], cell[d] + k, sizeof(int32_t));
      }
      Coord* xp[D];
      int32_t* cp[D];
      for (int d = 0; d < D; ++d) xp[d] = &xs[d], cp[d] = &cs[d];
      pos = P::template load<D>(xp, cp, 0);
      P::shift(pos, axis, cells, g_);
      P::template store<D>(xp, cp, 0, pos);
      for (int d = 0; d < D; ++d) {
        std::memcpy(x[d] + k, &xs[d], sizeof(Coord));
        if (P::cell_relative) std::memcpy(cell[d] + k, &cs[d], sizeof(int32_t));
      }
    }
  }

  // ---- removed particles and failure reports -------------------------------------------------
  // The fluid particles at these indices of hp_ (in the order before the reorder) are removed:
  // each is recorded with its state and reason, in id order.
  void record_lost(const int32_t* idx, size_t count) {
    const auto fv = hp_.fluid_view();
    const size_t first = lost_.size();
    for (size_t k = 0; k < count; ++k) {
      const int i = idx[k];
      const bool outside = !g_.inside(P::cell_of(P::template load<D>(fv.x, fv.cell, i), g_));
      lost_.push_back(hp_.lost_particle(i, g_, outside ? LostParticle::kLeftDomain : LostParticle::kDensityOutOfRange));
    }
    std::sort(lost_.begin() + std::ptrdiff_t(first), lost_.end(),
              [](const LostParticle& a, const LostParticle& b) { return a.id < b.id; });
  }
  [[noreturn]] void report_non_finite() const {
    pull(kSaved);
    const auto fv = hp_.fluid_view();
    for (int i = 0; i < fv.n; ++i) {
      bool ok = std::isfinite(double(fv.rho[i])) && std::isfinite(double(fv.dtc[i]));
      for (int d = 0; d < D; ++d) ok = ok && std::isfinite(double(fv.a[d][i]));
      if (!ok)
        throw SolverError(fmt::format("fluid particle {} has a non-finite density or acceleration (density {})",
                                      fv.id[i], double(fv.rho[i])));
    }
    throw SolverError("non-finite value in the force evaluation");
  }

  // The cells this process owns (all it holds in a single process).
  static CellBox<D> owned_box(const SolverSetup& s) {
    CellBox<D> b;
    for (int d = 0; d < D; ++d) {
      const bool all = s.own_hi[d] < s.own_lo[d];
      b.lo[d] = all ? s.cell_lo[d] : s.own_lo[d];
      b.hi[d] = all ? s.cell_lo[d] + s.ncell[d] - 1 : s.own_hi[d];
    }
    return b;
  }

  GridFrame<D> g_;
  Constants<Real, D> k_;
  double rho0_;
  int ncells_;
  CellBox<D> own_;
  bool decomposed_;
  mutable HostParticles<P, D> hp_;
  std::vector<int32_t> bstart_;  // boundary cell table (ncells_ + 1)
  std::vector<int32_t> wall_images_;  // periodic axes: image, original, image, original, ... (find_wall_images)
  std::unique_ptr<PhaseClock> clock_;
  Real rho_min_, rho_max_;        // the density range of a fluid particle (physics.rho_min/max)
  std::vector<LostParticle> lost_;  // removed since the last take_lost()
  ParticleExchange* exchange_ = nullptr;
  std::unique_ptr<ParticleExchange> periodic_exchange_;  // a single process's, with periodic axes
  size_t ghosts_ = 0;  // ghost particles in the arrays (a decomposed run's halo; backends keep it)
};

}  // namespace gridsph

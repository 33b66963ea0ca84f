#include "mpi/mpi_group.hpp"

#include <algorithm>
#include <cmath>

namespace gridsph::mpi {

namespace {
int cell_on(const SolverSetup& s, double x, int axis) {
  const int c = int(std::floor((x - s.grid_origin[axis]) / s.cell_size));
  return std::clamp(c, 0, s.ncell[axis] - 1);
}
}  // namespace

void particle_slabs(const SolverSetup& whole, const std::vector<double>& pos, int stride, std::vector<double> slabs[3]) {
  const int dim = whole.dim;
  for (int a = 0; a < 3; ++a) slabs[a].assign(size_t(a < dim ? whole.ncell[a] : 1), 0.0);
  const size_t n = pos.size() / size_t(stride);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) slabs[a][size_t(cell_on(whole, pos[i * size_t(stride) + size_t(a)], a))] += 1;
}

MpiGroup::MpiGroup(const Comm& comm, BalanceOptions balance) : comm_(comm), balance_(balance) {}

std::vector<double> MpiGroup::reduce(const std::vector<double>& mine, const std::vector<Op>& ops) {
  std::vector<double> s = mine, lo = mine, hi = mine;
  comm_.reduce(s, MPI_SUM);
  comm_.reduce(lo, MPI_MIN);
  comm_.reduce(hi, MPI_MAX);
  std::vector<double> out(mine.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = ops[i] == Op::sum ? s[i] : ops[i] == Op::min ? lo[i] : hi[i];
  return out;
}

SolverSetup MpiGroup::share(const Decomposition& dec) const {
  const SolverSetup& w = whole_;
  const int D = w.dim;
  int own_lo[3], own_hi[3], held_lo[3], held_hi[3];
  dec.owned(comm_.rank(), own_lo, own_hi);
  dec.held(comm_.rank(), held_lo, held_hi);
  SolverSetup s;
  s.dim = D;
  s.physics = w.physics;
  s.cell_size = w.cell_size;
  s.threads = w.threads;
  s.device = local_rank(comm_);
  s.n_fluid_total = w.n_fluid();
  for (int d = 0; d < 3; ++d) {
    s.grid_origin[d] = w.grid_origin[d];
    s.cell_lo[d] = d < D ? held_lo[d] : 0;
    s.ncell[d] = d < D ? held_hi[d] - held_lo[d] + 1 : 1;
    s.own_lo[d] = own_lo[d];
    s.own_hi[d] = own_hi[d];
  }
  auto inside = [&](const double* x, const int* lo, const int* hi) {
    for (int d = 0; d < D; ++d) {
      const int c = cell_on(w, x[d], d);
      if (c < lo[d] || c > hi[d]) return false;
    }
    return true;
  };
  for (size_t i = 0; i < w.n_fluid(); ++i) {
    const double* x = &w.fluid_pos[i * size_t(D)];
    if (!inside(x, own_lo, own_hi)) continue;
    s.fluid_pos.insert(s.fluid_pos.end(), x, x + D);
    if (!w.fluid_vel.empty())
      s.fluid_vel.insert(s.fluid_vel.end(), &w.fluid_vel[i * size_t(D)], &w.fluid_vel[i * size_t(D)] + D);
    s.fluid_id.push_back(w.fluid_id.empty() ? uint32_t(i) : w.fluid_id[i]);
  }
  if (!w.fluid_vel.empty() && s.fluid_vel.empty()) s.fluid_vel.clear();
  for (size_t i = 0; i < w.n_boundary(); ++i) {
    const double* x = &w.boundary_pos[i * size_t(D)];
    if (!inside(x, held_lo, held_hi)) continue;
    s.boundary_pos.insert(s.boundary_pos.end(), x, x + D);
    s.boundary_id.push_back(w.boundary_id.empty() ? uint32_t(w.n_fluid() + i) : w.boundary_id[i]);
  }
  return s;
}

SolverSetup MpiGroup::local_setup(const SolverSetup& whole) {
  whole_ = whole;
  std::vector<double> slabs[3];
  particle_slabs(whole, whole.fluid_pos, whole.dim, slabs);
  dec_ = decompose(whole.dim, whole.ncell, slabs, comm_.size());
  exchange_ = std::make_unique<HaloExchange>(comm_, dec_);
  return share(dec_);
}

void MpiGroup::maybe_rebalance(Solver& solver, long long step) {
  if (balance_.every <= 0 || step % balance_.every != 0) return;
  const std::vector<long long> counts = comm_.allgather((long long)solver.n_fluid());
  std::vector<double> work(counts.begin(), counts.end());
  const double imb = imbalance(work);
  if (step == 0 && rebalances_ == 0) imbalance_first_ = imb;
  imbalance_last_ = imb;
  if (imb <= balance_.threshold) return;
  // The particles per cell slab of every axis, over all ranks, from this rank's own particles.
  Snapshot snap;
  solver.snapshot(snap);
  const std::vector<double> fluid(snap.pos.begin(), snap.pos.begin() + std::ptrdiff_t(3 * snap.n_fluid));
  std::vector<double> slabs[3];
  particle_slabs(whole_, fluid, 3, slabs);
  for (int a = 0; a < 3; ++a) comm_.reduce(slabs[a], MPI_SUM);
  const Decomposition next = rebalance(dec_, slabs, balance_.max_step);
  bool moved = false;
  for (int a = 0; a < dec_.dim; ++a) moved = moved || next.cuts[a] != dec_.cuts[a];
  if (!moved) return;
  dec_ = next;
  solver.regrid(share(dec_));
  exchange_->set_decomposition(dec_);
  ++rebalances_;
}

nlohmann::json MpiGroup::report() {
  nlohmann::json j;
  j["ranks"] = comm_.size();
  j["blocks"] = {dec_.dims[0], dec_.dims[1], dec_.dims[2]};
  nlohmann::json cuts = nlohmann::json::array();
  for (int a = 0; a < dec_.dim; ++a) cuts.push_back(dec_.cuts[a]);
  j["cut_planes_cells"] = cuts;
  j["decomposition"] = dec_.describe();
  const auto& st = exchange_->stats();
  const std::vector<long long> ghosts = comm_.allgather(st.ghosts), migrated = comm_.allgather(st.migrated),
                               bytes = comm_.allgather(st.bytes_sent);
  const std::vector<long long> micro = comm_.allgather((long long)std::llround(st.seconds * 1e6));
  const double steps = std::max<long long>(st.steps, 1);
  nlohmann::json per = nlohmann::json::array();
  for (int r = 0; r < comm_.size(); ++r)
    per.push_back({{"rank", r},
                   {"halo_particles_per_step", double(ghosts[size_t(r)]) / steps},
                   {"migrated_per_step", double(migrated[size_t(r)]) / steps},
                   {"bytes_sent_per_step", double(bytes[size_t(r)]) / steps},
                   {"exchange_seconds", 1e-6 * double(micro[size_t(r)])}});
  j["per_rank"] = per;
  j["rebalances"] = rebalances_;
  j["imbalance_first"] = imbalance_first_;
  j["imbalance_last"] = imbalance_last_;
  return j;
}

}  // namespace gridsph::mpi

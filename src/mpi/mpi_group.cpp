#include "mpi/mpi_group.hpp"

#include <algorithm>
#include <cmath>

#include "mpi/decomposition_plan.hpp"

namespace gridsph::mpi {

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
  SolverSetup s = share_of(whole_, dec, comm_.rank());
  s.device = local_rank(comm_);
  return s;
}

SolverSetup MpiGroup::local_setup(const SolverSetup& whole) {
  whole_ = whole;
  dec_ = initial_decomposition(whole, comm_.size());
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
  j["cuda_aware_mpi"] = cuda_aware_mpi();
  j["halo_path"] = "host";  // GPU ranks: device pack, pinned host staging, MPI on host buffers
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

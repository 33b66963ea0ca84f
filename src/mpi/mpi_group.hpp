#pragma once
// The ranks of an mpirun as one run (model/run_group.hpp): the decomposition of the domain into
// blocks (mpi/decomposition.hpp), each rank's share of the case, its exchange with its
// neighbours (mpi/halo_exchange.hpp), dynamic load balancing, and the collectives of the run
// loop.
#include <memory>
#include <vector>

#include "model/run_group.hpp"
#include "mpi/decomposition.hpp"
#include "mpi/halo_exchange.hpp"
#include "mpi/mpi_comm.hpp"

namespace gridsph::mpi {

struct BalanceOptions {
  double threshold = 1.1;  // rebalance when max / mean of the ranks' particles exceeds it
  int every = 50;          // look every this many steps
  int max_step = 1;        // cells a cut plane moves at most per rebalance
};

class MpiGroup final : public RunGroup {
 public:
  explicit MpiGroup(const Comm& comm, BalanceOptions balance = {});

  int rank() const override { return comm_.rank(); }
  int size() const override { return comm_.size(); }
  bool any(bool mine) override { return comm_.any(mine); }
  long long sum(long long mine) override { return comm_.sum(mine); }
  void barrier() override { comm_.barrier(); }
  const void* mpi_comm() const override { return comm_.handle(); }
  std::vector<double> reduce(const std::vector<double>& mine, const std::vector<Op>& ops) override;
  std::vector<std::string> gather(const std::string& mine) override { return comm_.gather(mine); }

  SolverSetup local_setup(const SolverSetup& whole) override;
  ParticleExchange* exchange() override { return exchange_.get(); }
  void maybe_rebalance(Solver& solver, long long step) override;
  nlohmann::json report() override;

  const Decomposition& decomposition() const { return dec_; }
  const HaloExchange* halo() const { return exchange_.get(); }

 private:
  SolverSetup share(const Decomposition& dec) const;  // this rank's part of whole_

  const Comm& comm_;
  BalanceOptions balance_;
  SolverSetup whole_;  // the whole case's particles (the boundary's shares are cut again on a rebalance)
  Decomposition dec_;
  std::unique_ptr<HaloExchange> exchange_;
  int rebalances_ = 0;
  double imbalance_first_ = 1, imbalance_last_ = 1;
};

}  // namespace gridsph::mpi

#pragma once
// The processes of one run as the run loop sees them: one for a plain run (SingleProcess), or
// MPI's ranks under mpirun (src/mpi/mpi_group.hpp). Every collective is called by every process
// in the same order; results are the same everywhere unless said otherwise.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/solver.hpp"
#include "model/solver_setup.hpp"

namespace gridsph {

class ParticleExchange;

class RunGroup {
 public:
  virtual ~RunGroup() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  bool root() const { return rank() == 0; }

  // ---- collectives -------------------------------------------------------------------------
  virtual bool any(bool mine) = 0;
  virtual long long sum(long long mine) = 0;
  virtual void barrier() = 0;
  enum class Op { sum, min, max };
  // Element-wise reductions of equally long vectors.
  virtual std::vector<double> reduce(const std::vector<double>& mine, const std::vector<Op>& ops) = 0;
  // Every process's bytes, in rank order, on the root; empty elsewhere.
  virtual std::vector<std::string> gather(const std::string& mine) = 0;
  // The MPI communicator of the processes (a const MPI_Comm*, for parallel HDF5 files written
  // together), or null for a single process.
  virtual const void* mpi_comm() const = 0;

  // ---- the decomposition -------------------------------------------------------------------
  // This process's part of the whole run's setup (the whole of it for a single process).
  virtual SolverSetup local_setup(const SolverSetup& whole) = 0;
  // The exchange its solver needs, or null.
  virtual ParticleExchange* exchange() = 0;
  // Called between steps: moves the blocks' planes when the work is out of balance.
  virtual void maybe_rebalance(Solver& solver, long long step) = 0;
  // For run.json: ranks, blocks, exchange statistics.
  virtual nlohmann::json report() = 0;  // collective
};

// A run in one process.
class SingleProcess final : public RunGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  bool any(bool mine) override { return mine; }
  long long sum(long long mine) override { return mine; }
  void barrier() override {}
  std::vector<double> reduce(const std::vector<double>& mine, const std::vector<Op>&) override { return mine; }
  std::vector<std::string> gather(const std::string& mine) override { return {mine}; }
  const void* mpi_comm() const override { return nullptr; }
  SolverSetup local_setup(const SolverSetup& whole) override { return whole; }
  ParticleExchange* exchange() override { return nullptr; }
  void maybe_rebalance(Solver&, long long) override {}
  nlohmann::json report() override { return {{"ranks", 1}}; }
};

}  // namespace gridsph

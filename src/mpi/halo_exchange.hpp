#pragma once
// The exchange of a decomposed run (particles/layer_exchange.hpp) over MPI: each stage's messages
// go to the neighbour below and the one above with MPI_Sendrecv (2 D messages a stage; on a
// periodic axis the end blocks are neighbours across the wrap, a block spanning the axis its own).
// Every message is bytes: [count][flags][the packed fields]. The time step is an MPI_Allreduce.
#include "mpi/decomposition.hpp"
#include "mpi/mpi_comm.hpp"
#include "particles/layer_exchange.hpp"

namespace gridsph::mpi {

class HaloExchange final : public LayerExchange {
 public:
  HaloExchange(const Comm& comm, const Decomposition& dec);
  void set_decomposition(const Decomposition& dec);
  void reduce(ForceSummary& r) override;

 protected:
  void swap(int axis, int kind, const PackedParticles& to_lower, const PackedParticles& to_upper,
            PackedParticles& from_lower, PackedParticles& from_upper) override;

 private:
  static ExchangeBlock block_of(const Decomposition& dec, int rank);
  const Comm& comm_;
};

}  // namespace gridsph::mpi

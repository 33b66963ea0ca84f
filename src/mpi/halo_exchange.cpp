#include "mpi/halo_exchange.hpp"

#include <chrono>
#include <cstring>
#include <string>
#include <stdexcept>

#include "core/particle_fields.hpp"

namespace gridsph::mpi {

namespace {

std::string serialise(const PackedParticles& p) {
  std::string s(12 + p.bytes.size(), '\0');
  const uint64_t n = p.count;
  const uint32_t f = p.flags;
  std::memcpy(s.data(), &n, 8);
  std::memcpy(s.data() + 8, &f, 4);
  if (!p.bytes.empty()) std::memcpy(s.data() + 12, p.bytes.data(), p.bytes.size());
  return s;
}

PackedParticles deserialise(const std::string& s) {
  PackedParticles p;
  if (s.empty()) return p;  // no neighbour on that side
  if (s.size() < 12) throw std::runtime_error("halo exchange: a message shorter than its header");
  uint64_t n = 0;
  uint32_t f = 0;
  std::memcpy(&n, s.data(), 8);
  std::memcpy(&f, s.data() + 8, 4);
  p.count = n;
  p.flags = f;
  p.bytes.assign(s.begin() + 12, s.end());
  return p;
}

// MPI tags of the messages of one step: a distinct pair per kind and axis.
int tag_of(int kind, int axis) { return 100 + 16 * kind + 2 * axis; }

}  // namespace

ExchangeBlock HaloExchange::block_of(const Decomposition& dec, int rank) {
  ExchangeBlock b;
  b.dim = dec.dim;
  dec.owned(rank, b.own_lo, b.own_hi);
  for (int a = 0; a < 3; ++a) {
    b.lower[a] = a < dec.dim ? dec.neighbour(rank, a, -1) : -1;
    b.upper[a] = a < dec.dim ? dec.neighbour(rank, a, +1) : -1;
    b.period[a] = a < dec.dim ? dec.period[a] : 0;
    b.halo[a] = dec.halo[a];
  }
  return b;
}

HaloExchange::HaloExchange(const Comm& comm, const Decomposition& dec)
    : LayerExchange(block_of(dec, comm.rank())), comm_(comm) {}

void HaloExchange::set_decomposition(const Decomposition& dec) { set_block(block_of(dec, comm_.rank())); }

// Sends to_lower down and to_upper up, receives what the neighbours send this way; counts bytes.
void HaloExchange::swap(int axis, int kind, const PackedParticles& to_lower, const PackedParticles& to_upper,
                        PackedParticles& from_lower, PackedParticles& from_upper) {
  const int tag = tag_of(kind, axis);
  const int lower = neighbour_below(axis), upper = neighbour_above(axis);
  const int lo = lower >= 0 ? lower : MPI_PROC_NULL;
  const int hi = upper >= 0 ? upper : MPI_PROC_NULL;
  const std::string down = lo != MPI_PROC_NULL ? serialise(to_lower) : std::string();
  const std::string up = hi != MPI_PROC_NULL ? serialise(to_upper) : std::string();
  from_upper = deserialise(comm_.sendrecv(down, lo, hi, tag));
  from_lower = deserialise(comm_.sendrecv(up, hi, lo, tag + 4));
  stats_.bytes_sent += (long long)(down.size() + up.size());
}

void HaloExchange::reduce(ForceSummary& r) {
  const auto t0 = Clock::now();
  r.dt_min = comm_.min(r.dt_min);
  r.non_finite = int(comm_.sum(r.non_finite));
  stats_.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace gridsph::mpi

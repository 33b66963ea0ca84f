#pragma once
// Controls and counters of the emulated CUDA device that have no CUDA counterpart (for tests).
#include <cstdint>

namespace gridsph_emu {

// Seed of the order in which launches visit blocks and the threads within each block. Default:
// the environment variable GRIDSPH_EMU_SEED (decimal or 0x-hex) when set, else a fixed value, so
// a run is reproducible; a different seed exposes kernels whose result depends on that order.
void set_seed(std::uint64_t seed);
std::uint64_t seed();

struct Stats {
  std::uint64_t launches = 0;            // kernels run (refused launches not counted)
  std::uint64_t bytes_copied = 0;        // by cudaMemcpy and cudaMemcpyAsync
  std::uint64_t allocations_live = 0;    // cudaMalloc'ed, not yet freed
  std::uint64_t pinned_allocations_live = 0;  // cudaMallocHost'ed, not yet freed
  std::uint64_t device_bytes_live = 0;   // requested bytes of the live cudaMalloc allocations
  std::uint64_t peak_device_bytes = 0;   // maximum of device_bytes_live so far
};
Stats stats();

}  // namespace gridsph_emu

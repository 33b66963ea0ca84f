#pragma once
// checkpoint.bin: the exact state of a run (the loop's counters and every saved particle field),
// so that `gridsph run --resume` continues bit for bit. Written atomically (a crash or a kill
// leaves the previous checkpoint intact).
//
// Layout (little-endian): magic "GRIDSPHC", u32 format version, u64 payload length, u64 payload
// checksum (64-bit FNV-1a), then the payload: precision name (u32 length + bytes), dimension (u32),
// the loop state (each counter as a fixed-size field) and the solver's state.
#include <cstdint>
#include <string>

#include "model/run_group.hpp"
#include "model/solver.hpp"

namespace gridsph {

inline constexpr uint32_t kCheckpointFormat = 3;  // 3: the boundary particles' density

// The loop's own state, saved with the solver's so a resumed run continues exactly.
struct LoopState {
  double t = 0;
  double dt_prev = 0;
  long long step = 0;
  long long next_out = 0;  // index of the next output time
  long long frames = 0;    // frames written
  long long lost = 0;      // fluid particles removed so far
};

// Every process's own particles, merged into one file by the root (any process count can resume
// it: each keeps what lies in its cells).
void write_checkpoint(const std::string& path, const Solver& s, const LoopState& ls, RunGroup& group);

// The saved states of several processes (Solver::save_state of each) as one: each array the
// concatenation of theirs, in rank order.
std::string merge_states(const std::vector<std::string>& states);

// Loads path into s and returns the loop state. Every defect is an InputError naming the file:
// missing, not a checkpoint, another format version, truncated, corrupted (checksum), or
// written for another precision mode, dimension or particle set.
LoopState read_checkpoint(const std::string& path, Solver& s);

// 64-bit FNV-1a of a byte range (the checkpoint's checksum).
uint64_t fnv1a64(const void* data, size_t bytes);

}  // namespace gridsph

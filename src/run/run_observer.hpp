#pragma once
// Something that watches a run while it goes (the live view): the loop offers it a snapshot
// when it asks for one, lets it pause the run, and stops as on SIGINT when it asks to. It never
// changes what the run computes or writes.
#include "model/snapshot.hpp"

namespace gridsph {

struct RunProgress {
  double t = 0;
  long long step = 0;
  double steps_per_s = 0;
  long long particles_lost = 0;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // After each step: true when the observer wants a snapshot now (it chooses how often).
  virtual bool wants_snapshot(long long step) = 0;
  virtual void on_snapshot(const Snapshot& s, const RunProgress& p) = 0;
  // Returns at once unless the user paused the run.
  virtual void wait_while_paused() = 0;
  virtual bool stop_requested() = 0;
};

}  // namespace gridsph

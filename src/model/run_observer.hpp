#pragma once
// What the run loop offers a watcher such as the live view (gridsph run --view), without
// depending on it: every call is made on the loop's thread, between two steps, and none of them
// may change the simulation (the snapshot it is handed is a copy of the state the loop already
// has). An observer that wants to stop the run makes the loop take its interrupt path
// (checkpoint, last frame, exit 130), exactly as SIGINT does.
#include <cstddef>  // snapshot.hpp uses size_t

#include "model/snapshot.hpp"

namespace gridsph {

struct LiveStats {
  double t = 0;                  // simulated time of the snapshot [s]
  long long step = 0;            // its step number
  double steps_per_s = 0;        // the loop's average since it started (this run)
  long long particles_lost = 0;  // fluid particles removed so far (lost_particles.csv)
};

class DeviceFrameSource;  // model/device_frames.hpp

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Asked once a step, after the density/force pass: does the observer want this step's state?
  // Cheap (no locks); the observer chooses how often, so that watching costs the loop little.
  virtual bool wants_frame(long long step) = 0;
  // The state at that step (fluid first, as Snapshot says). Copied; never waits for a consumer.
  virtual void submit(const Snapshot& s, const LiveStats& st) = 0;
  // Called before each step: returns at once unless the observer holds the run (a pause).
  virtual void wait_while_paused() = 0;
  // True once the observer asks the run to stop (then treated as an interrupt).
  virtual bool stop_requested() const = 0;

  // Frames on the device (model/device_frames.hpp). The loop offers its solver's source before
  // the first step (null: it has none) and withdraws it (null again) before the solver goes;
  // the withdrawal returns once the observer no longer uses it. While the observer says
  // takes_device_frames(), a frame it wants goes to submit_staged() instead of submit().
  virtual void offer_device_frames(DeviceFrameSource*) {}
  virtual bool takes_device_frames() const { return false; }
  virtual void submit_staged(const LiveStats&) {}
};

}  // namespace gridsph

#pragma once
// gridsph run --view: a window that shows the particles while the run goes on.
//
// The window lives on its own thread, and every GLFW and OpenGL call stays there. The run loop
// (through model/run_observer.hpp) asks wants_frame() once a step and, when it says so, hands a
// snapshot to submit(), which copies it into a back buffer and swaps it with the buffer the
// window takes its next picture from (two pointer swaps under a mutex: the solver never waits
// for drawing). How often: every k steps, k adapted from the measured cost of a snapshot and of
// a step so that snapshots take at most kBudget (5 %) of the loop's time, and never more often
// than the window takes them in (kMaxFps, and the window thread busy at most kDrawDuty of the
// time, kDrawDutyBusy when the solver's threads take every core: with a software renderer it
// shares the solver's cores; it also runs at a lower
// priority, kNice, and the solver's thread never wakes it). Keys: space pause/resume (the loop waits in
// wait_while_paused()), s one step, q/Esc or closing the window stop the run as SIGINT does.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "model/run_observer.hpp"
#include "view/view_error.hpp"

namespace gridsph::view {

using gridsph::LiveStats;

struct LiveViewReport {
  long long frames_drawn = 0;   // pictures the window drew
  double fps = 0;               // of them, per second the window was open
  double draw_fps = 0;          // pictures per second of the window thread's drawing time
  long long snapshots = 0;      // frames the loop handed over
  int k_final = 0;              // the last k (steps per snapshot)
  double solver_slowdown = 0;   // fraction of the loop's time spent taking and handing over snapshots
  double loop_s = 0;            // the loop's time while watched (pauses left out)
  std::string renderer;         // GL_RENDERER
  std::string error;            // set when the window failed during the run (the run went on)
  std::string frames_path = "host";  // "device (CUDA-OpenGL interop)" once the window took device frames
  long long device_frames = 0;  // pictures of frames written on the device
};

class LiveView : public RunObserver {
 public:
  static constexpr double kBudget = 0.05;  // aim: snapshots cost <= 5 % of the loop (issue: < 10 %)
  static constexpr double kMaxFps = 30;
  static constexpr double kDrawDuty = 0.1;  // the window thread's share of a core, at most
  // ... when the solver has a thread on every core. Its threads wait for each other at every
  // loop's end, so whatever the window takes from one of them the whole step loses: at 0.1 the
  // 2-thread solver lost 10.8 % on the 2-core machine (docs/view.md).
  static constexpr double kDrawDutyBusy = 0.04;
  static constexpr int kNice = 10;          // the window thread's priority below the solver's

  // Opens the window on its own thread. Throws ViewUnavailable with a clear message when no
  // display can be opened (no DISPLAY, no X server, no GL 3.3). spacing: the case's dx (0: from
  // the first frame). Screenshots taken with 'p' go into screenshot_dir. cores_busy: the solver
  // runs a thread on every core (the window then keeps to kDrawDutyBusy).
  static std::unique_ptr<LiveView> open(int dim, const double domain_min[3], const double domain_max[3],
                                        const std::string& title, const std::string& screenshot_dir,
                                        double spacing = 0, bool cores_busy = false);
  ~LiveView() override;

  bool wants_frame(long long step) override;
  void submit(const Snapshot& s, const LiveStats& st) override;
  // Device frames (model/device_frames.hpp): the window registers its vertex buffer with the
  // source once it has shown the first frame (from the host: it fixes the framing); from then on
  // frames are staged on the device. Where interop is not available the view stays on the host
  // path and says so. Withdrawing (null) waits until the window no longer uses the source.
  void offer_device_frames(DeviceFrameSource* src) override;
  bool takes_device_frames() const override { return device_on_.load(std::memory_order_acquire); }
  void submit_staged(const LiveStats& st) override;
  void wait_while_paused() override;
  bool stop_requested() const override { return stop_.load(std::memory_order_relaxed); }
  // Taken by the window thread at its next picture (at the latest when closing).
  void request_screenshot(const std::string& png_path);
  // Draws the last frame handed over, takes the pending screenshots, joins the window thread.
  LiveViewReport close();

 private:
  struct Frame;
  LiveView();
  void window_main(int dim, const double* lo, const double* hi, std::string title, double spacing,
                   std::exception_ptr* open_error);

  using Clock = std::chrono::steady_clock;
  // After a frame was handed over (host or device) at t0: pause bookkeeping and the next k.
  void handed_over(const LiveStats& st, Clock::time_point t0);
  std::thread thread_;
  std::string screenshot_dir_;

  // shared with the window thread (under m_)
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::unique_ptr<Frame> ready_;  // the newest frame handed over
  bool fresh_ = false, closing_ = false, alive_ = false, opened_ = false, paused_ = false;
  int step_tokens_ = 0;
  std::vector<std::string> shots_;
  DeviceFrameSource* offered_ = nullptr;  // the loop's device frames, until withdrawn
  bool withdraw_ = false;                 // the loop asks the window to let go of offered_
  DeviceFrameSource* source_ = nullptr;   // the loop's thread: what submit_staged() stages into
  std::atomic<bool> device_on_{false};    // the window writes device frames
  std::atomic<bool> stop_{false}, hold_{false}, force_{false}, pause_pending_{false}, inert_{false};
  std::atomic<double> min_interval_s_{0};  // the window's pacing: seconds between pictures
  double draw_duty_ = kDrawDuty;            // set by open(), before the window thread starts
  LiveViewReport report_;

  // the loop's thread only
  std::unique_ptr<Frame> back_;
  bool started_ = false, frame_open_ = false, closed_ = false;
  Clock::time_point t_first_, last_, frame_t0_, t_mark_;  // t_mark_: the loop's last call
  double step_ema_ = 0, cost_ema_ = 0, pending_cost_ = 0, pending_pause_ = 0, snapshot_s_ = 0, paused_s_ = 0;
  long long next_ = 0, snapshots_ = 0;
  int k_ = 1;
};

}  // namespace gridsph::view

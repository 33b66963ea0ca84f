#include "view/live_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <future>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "model/device_frames.hpp"
#include "view/viewer.hpp"
#include "view/window.hpp"

namespace gridsph::view {

struct LiveView::Frame {
  ViewFrame vf;
  LiveStats st;
};

namespace {
double secs(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }
void copy_snapshot(const Snapshot& s, Snapshot& d) {
  d.dim = s.dim;
  d.t = s.t;
  d.step = s.step;
  d.n_fluid = s.n_fluid;
  d.n_boundary = s.n_boundary;
  d.pos = s.pos;  // vector assignment keeps the capacity: no allocation after the first frame
  d.vel = s.vel;
  d.rho = s.rho;
  d.p = s.p;
  d.id = s.id;
  d.type = s.type;
}
}  // namespace

LiveView::LiveView() : ready_(std::make_unique<Frame>()), back_(std::make_unique<Frame>()) {}

LiveView::~LiveView() {
  if (!closed_) close();
}

std::unique_ptr<LiveView> LiveView::open(int dim, const double domain_min[3], const double domain_max[3],
                                         const std::string& title, const std::string& screenshot_dir,
                                         double spacing, bool cores_busy) {
  std::unique_ptr<LiveView> v(new LiveView());
  v->screenshot_dir_ = screenshot_dir;
  v->draw_duty_ = cores_busy ? kDrawDutyBusy : kDrawDuty;
  std::exception_ptr err;
  v->thread_ = std::thread(&LiveView::window_main, v.get(), dim, domain_min, domain_max, title, spacing, &err);
  {
    std::unique_lock lk(v->m_);
    v->cv_.wait(lk, [&] { return v->opened_; });
  }
  if (err) {
    v->thread_.join();
    v->closed_ = true;
    std::rethrow_exception(err);
  }
  return v;
}

void LiveView::window_main(int dim, const double* lo_in, const double* hi_in, std::string title, double spacing,
                           std::exception_ptr* open_error) {
  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = lo_in[d];
    hi[d] = hi_in[d];
  }
  // The window thread, and the rasteriser threads a software renderer starts from it, run at a
  // lower priority than the solver: where they share its cores, the solver goes first.
  setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), kNice);
  std::unique_ptr<Viewer> viewer;
  try {
    viewer = std::make_unique<Viewer>(1024, 768, title, true, dim, spacing, lo, hi);
    report_.renderer = viewer->renderer_name();
  } catch (...) {
    *open_error = std::current_exception();
  }
  {
    std::lock_guard lk(m_);
    opened_ = true;
    alive_ = viewer != nullptr;
  }
  cv_.notify_all();
  if (!viewer) return;

  auto front = std::make_unique<Frame>();
  bool have = false;
  // Device frames: the window's side (model/device_frames.hpp). shown_st: what the loop said of
  // the frame on show, whichever path it took.
  bool on_device = false, interop_failed = false;
  LiveStats shown_st;
  auto let_go = [&] {  // unregister the buffer; the loop's withdrawal waits for this
    if (on_device) viewer->detach_device();
    on_device = false;
    device_on_ = false;
  };
  auto try_attach = [&] {
    DeviceFrameSource* src;
    {
      std::lock_guard lk(m_);
      src = withdraw_ ? nullptr : offered_;
    }
    if (!src || on_device || interop_failed || !viewer->has_frame()) return;
    if (const char* e = std::getenv("GRIDSPH_VIEW_INTEROP"); e && std::string(e) == "0") {
      interop_failed = true;
      fmt::print(stderr, "gridsph: view: frames go through the host (GRIDSPH_VIEW_INTEROP=0)\n");
      return;
    }
    try {
      viewer->attach_device(src);
      on_device = true;
      report_.frames_path = "device (CUDA-OpenGL interop)";
      device_on_.store(true, std::memory_order_release);
      fmt::print(stderr, "gridsph: view: frames stay on the device (CUDA-OpenGL interop)\n");
    } catch (const std::exception& e) {
      interop_failed = true;
      fmt::print(stderr, "gridsph: view: CUDA-OpenGL interop not available ({}): frames go through the host\n",
                 e.what());
    }
  };
  auto take_device = [&] {
    if (!on_device) return false;
    try {
      LiveStats st;
      if (!viewer->show_device_frame(st)) return false;
      shown_st = st;
      ++report_.device_frames;
      return true;
    } catch (const std::exception& e) {  // back to the host path for the rest of the run
      fmt::print(stderr, "gridsph: view: a device frame failed ({}): frames go through the host\n", e.what());
      interop_failed = true;
      let_go();
      return false;
    }
  };
  auto serve_withdrawal = [&] {
    {
      std::lock_guard lk(m_);
      if (!withdraw_ || offered_ == nullptr) return;
    }
    take_device();  // the last staged frame, before the source goes
    let_go();
    {
      std::lock_guard lk(m_);
      offered_ = nullptr;
      withdraw_ = false;
    }
    cv_.notify_all();
  };
  const auto t_open = Clock::now();
  auto last_draw = t_open - std::chrono::seconds(1);
  double draw_s = 0;
  long long drawn = 0;
  // shots: the screenshots asked for before this picture (and so after the frame they mean was
  // handed over: take_fresh() runs after they are collected).
  auto draw = [&](const std::vector<std::string>& shots) {
    OverlayInfo info;
    info.title = title;
    if (have) {
      info.t = shown_st.t;
      info.step = shown_st.step;
      info.steps_per_s = shown_st.steps_per_s;
      info.lost = shown_st.particles_lost;
    }
    const double open_s = secs(Clock::now() - t_open);
    info.fps = open_s > 0 ? double(drawn) / open_s : 0;
    if (stop_) info.status = "stopping";
    else if (hold_) info.status = "paused (space resumes, s steps)";
    else if (pause_pending_) info.status = "pausing";
    const auto t0 = Clock::now();
    viewer->draw(info, nullptr);
    draw_s += secs(Clock::now() - t0);
    ++drawn;
    last_draw = Clock::now();
    for (std::string s : shots) {
      if (s.empty())
        s = (std::filesystem::path(screenshot_dir_) / fmt::format("view_step_{:08d}.png", have ? front->st.step : 0))
                .string();
      try {
        viewer->save_png(s);
        fmt::print(stderr, "gridsph: view: screenshot {}\n", s);
      } catch (const std::exception& e) {
        fmt::print(stderr, "gridsph: view: {}\n", e.what());
      }
    }
  };
  auto take_shots = [&] {
    std::vector<std::string> shots;
    std::lock_guard lk(m_);
    shots.swap(shots_);
    return shots;
  };
  auto take_fresh = [&] {
    std::lock_guard lk(m_);
    if (!fresh_) return false;
    std::swap(ready_, front);
    fresh_ = false;
    return true;
  };

  // Pacing: at most kMaxFps pictures a second, and the window thread busy (taking in a frame and
  // drawing it) at most draw_duty_ of the time, so that a software renderer sharing the CPU
  // cores with the solver slows it little.
  double busy_ema = 0;
  auto min_interval = [&] { return std::max(1.0 / kMaxFps, busy_ema / draw_duty_); };
  try {
    for (;;) {
      {
        std::lock_guard lk(m_);
        if (closing_) break;
      }
      // The loop never wakes this thread (no X11 traffic on the solver's thread): it looks for a
      // new frame when its pacing allows the next picture, or on input.
      const double since_draw = secs(Clock::now() - last_draw);
      min_interval_s_ = min_interval();
      viewer->window().wait_events(std::clamp(min_interval() - since_draw, 1e-3, 0.25));
      for (auto a : viewer->take_actions()) {
        std::lock_guard lk(m_);
        switch (a) {
          case Viewer::Action::toggle_pause:
            if (paused_) {
              paused_ = false;
              hold_ = false;
            } else if (!pause_pending_) {
              pause_pending_ = true;
              force_ = true;
            }
            break;
          case Viewer::Action::step:
            if (paused_)
              ++step_tokens_;
            else {
              pause_pending_ = true;
              force_ = true;
            }
            break;
          case Viewer::Action::step_back: break;  // a live run cannot go back
          case Viewer::Action::screenshot:
            shots_.emplace_back();  // named after the frame it shows, when it is taken
            viewer->mark_dirty();
            break;
          case Viewer::Action::quit: stop_ = true; break;
        }
        cv_.notify_all();
      }
      if (viewer->window().close_requested() && !stop_) {
        stop_ = true;
        cv_.notify_all();
      }
      const auto shots = take_shots();
      const auto t0 = Clock::now();
      const bool due = secs(t0 - last_draw) >= min_interval() || !shots.empty() || hold_;
      bool took = false;
      serve_withdrawal();
      // A host frame handed over before the loop saw that the window takes device frames is
      // dropped: uploading it would replace the storage of the buffer the device writes.
      if (due && take_fresh() && !on_device) {
        viewer->show(front->vf);
        shown_st = front->st;
        have = took = true;
        try_attach();
      }
      if (due && !took && take_device()) have = took = true;
      if (took || viewer->needs_redraw() || !shots.empty() || secs(Clock::now() - last_draw) > 1.0) {
        draw(shots);
        const double busy = secs(Clock::now() - t0);
        if (drawn > 2)  // the first pictures compile shaders (a software renderer JIT-compiles them)
          busy_ema = busy_ema > 0 ? 0.8 * busy_ema + 0.2 * busy : busy;
      }
    }
    // closing: the last frame handed over, and the screenshots asked for
    serve_withdrawal();
    const auto shots = take_shots();
    if (take_fresh()) {
      if (viewer->device_attached()) let_go();  // a host frame after device ones: the buffer is the host's again
      viewer->show(front->vf);
      shown_st = front->st;
      have = true;
    }
    draw(shots);
    let_go();
  } catch (const std::exception& e) {
    // The window failed mid-run: the run goes on unwatched.
    try {
      let_go();
    } catch (...) {
    }
    report_.error = e.what();
    inert_ = true;
    hold_ = false;
    std::lock_guard lk(m_);
    paused_ = false;
    cv_.notify_all();
  }
  const double open_s = secs(Clock::now() - t_open);
  report_.frames_drawn = drawn;
  report_.fps = open_s > 0 ? double(drawn) / open_s : 0;
  report_.draw_fps = draw_s > 0 ? double(drawn) / draw_s : 0;
  {
    std::lock_guard lk(m_);
    alive_ = false;
  }
  cv_.notify_all();  // a withdrawal waiting for the window
  viewer.reset();
}

bool LiveView::wants_frame(long long step) {
  if (inert_.load(std::memory_order_relaxed)) return false;
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    t_first_ = now;
    next_ = step;
  } else {
    const double dt = secs(now - last_) - pending_cost_ - pending_pause_;
    if (dt > 0) step_ema_ = step_ema_ > 0 ? 0.95 * step_ema_ + 0.05 * dt : dt;
  }
  pending_cost_ = pending_pause_ = 0;
  last_ = t_mark_ = now;
  const bool forced = force_.load(std::memory_order_relaxed) && force_.exchange(false);
  if (forced || step >= next_) {
    frame_t0_ = now;
    frame_open_ = true;
    return true;
  }
  return false;
}

void LiveView::submit(const Snapshot& s, const LiveStats& st) {
  if (inert_.load(std::memory_order_relaxed)) return;
  const auto t0 = frame_open_ ? frame_t0_ : Clock::now();
  copy_snapshot(s, back_->vf.snap);
  back_->vf.snap.t = st.t;
  back_->vf.snap.step = st.step;
  back_->st = st;
  {
    std::lock_guard lk(m_);
    std::swap(back_, ready_);
    fresh_ = true;
  }
  handed_over(st, t0);
}

void LiveView::submit_staged(const LiveStats& st) {
  if (inert_.load(std::memory_order_relaxed) || !source_) return;
  const auto t0 = frame_open_ ? frame_t0_ : Clock::now();
  source_->stage(st);  // the window takes it from the source's own triple buffer
  handed_over(st, t0);
}

void LiveView::offer_device_frames(DeviceFrameSource* src) {
  std::unique_lock lk(m_);
  if (src) {
    offered_ = source_ = src;
    withdraw_ = false;
    return;
  }
  if (!offered_) return;
  // The window writes the last staged frame and lets go of the source before the solver goes.
  withdraw_ = true;
  if (alive_) Window::wake();
  cv_.wait(lk, [&] { return offered_ == nullptr || !alive_; });
  offered_ = source_ = nullptr;
  device_on_ = false;
}

void LiveView::handed_over(const LiveStats& st, Clock::time_point t0) {
  bool paused;
  {
    std::lock_guard lk(m_);
    if (pause_pending_) {
      pause_pending_ = false;
      paused_ = true;
      hold_ = true;
    }
    paused = paused_;
  }
  if (paused) fmt::print(stderr, "gridsph: view: paused at step {}, t = {:.9g} s\n", st.step, st.t);
  const auto t1 = Clock::now();
  t_mark_ = t1;
  const double cost = secs(t1 - t0);
  frame_open_ = false;
  snapshot_s_ += cost;
  pending_cost_ += cost;
  ++snapshots_;
  if (!started_) {  // a frame the loop forced before ever asking
    started_ = true;
    t_first_ = t0;
    last_ = t_mark_ = t1;
  }
  cost_ema_ = snapshots_ == 1 ? cost : 0.8 * cost_ema_ + 0.2 * cost;
  if (step_ema_ > 0) {
    const double k_cost = std::ceil(cost_ema_ / (kBudget * step_ema_));
    // no more snapshots than the window takes in (it paces itself: kMaxFps, draw_duty_)
    const double k_rate = std::ceil(std::max(1.0 / kMaxFps, min_interval_s_.load()) / step_ema_);
    k_ = int(std::clamp(std::max(k_cost, k_rate), 1.0, 1e7));
  }
  next_ = st.step + k_;
}

void LiveView::wait_while_paused() {
  if (!hold_.load(std::memory_order_relaxed)) return;
  const auto t0 = Clock::now();
  {
    std::unique_lock lk(m_);
    cv_.wait(lk, [&] { return !paused_ || step_tokens_ > 0 || stop_ || inert_; });
    if (paused_ && step_tokens_ > 0 && !stop_) {
      --step_tokens_;
      force_ = true;  // show the state after this step
    }
  }
  const auto t1 = Clock::now();
  const double w = secs(t1 - t0);
  pending_pause_ += w;
  paused_s_ += w;
  t_mark_ = t1;
}

void LiveView::request_screenshot(const std::string& png_path) {
  std::lock_guard lk(m_);
  shots_.push_back(png_path);
  if (alive_) Window::wake();
}

LiveViewReport LiveView::close() {
  if (closed_) return report_;
  {
    std::lock_guard lk(m_);
    closing_ = true;
    if (alive_) Window::wake();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  closed_ = true;
  report_.snapshots = snapshots_;
  report_.k_final = k_;
  report_.loop_s = started_ ? std::max(0.0, secs(t_mark_ - t_first_) - paused_s_) : 0;
  report_.solver_slowdown = report_.loop_s > 0 ? snapshot_s_ / report_.loop_s : 0;
  return report_;
}

}  // namespace gridsph::view

#include "view/replay.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "case/input_error.hpp"
#include "view/run_folder.hpp"
#include "view/viewer.hpp"
#include "view/window.hpp"

namespace gridsph::view {
namespace {

using Clock = std::chrono::steady_clock;
double secs(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

OverlayInfo info_for(const RunFolder& rf, size_t i, double fps) {
  OverlayInfo info;
  info.title = rf.title;
  info.t = rf.frames.empty() ? 0 : rf.frames[i].time;
  info.fps = fps;
  info.frame_text = rf.frames.empty() ? "waiting for frames" : fmt::format("frame {} / {}", i + 1, rf.frames.size());
  return info;
}

int screenshot(const ReplayOptions& opt, RunFolder& rf, ColorField field) {
  if (rf.frames.empty()) throw InputError(rf.dir, 0, "", "", "the run has written no frame yet (frames.pvd or frames.hdf.series)");
  const size_t i = std::isnan(opt.time) ? rf.frames.size() - 1 : rf.nearest(opt.time);
  Viewer v(opt.width, opt.height, rf.title, false, rf.dim, rf.dx, rf.domain_lo, rf.domain_hi);
  if (field == ColorField::distance && rf.reference_dir.empty())
    throw InputError(opt.dir, 0, "--color", "distance", "colouring by distance needs a compare folder with a double run");
  // the framing comes from the first frame, as in the window
  if (i != 0) v.show(rf.load(0));
  const ViewFrame f = rf.load(i);
  if (field == ColorField::distance && f.distance.empty())
    throw InputError(opt.dir, 0, "--time", fmt::format("{}", rf.frames[i].time), "double has no frame at this time");
  v.show(f);
  v.set_field(field);
  const OverlayInfo info = info_for(rf, i, 0);
  v.draw(info, nullptr);  // Dear ImGui lays its panel out on the first frame
  v.draw(info, nullptr);
  v.save_png(opt.screenshot);
  fmt::print(stderr, "gridsph view: wrote {} ({}x{}, frame t = {:.9g} s, {} particles, coloured by {}, drawn by {} in {})\n",
             opt.screenshot, v.width(), v.height(), rf.frames[i].time, f.snap.size(), field_name(v.field()),
             v.renderer_name(), v.window().platform());
  if (opt.bench_frames > 0) {
    v.finish();
    auto t0 = Clock::now();
    for (int k = 0; k < opt.bench_frames; ++k) {
      v.show(f);
      v.draw(info, nullptr);
    }
    v.finish();
    const double with_upload = secs(Clock::now() - t0);
    t0 = Clock::now();
    for (int k = 0; k < opt.bench_frames; ++k) {
      v.mark_dirty();
      v.draw(info, nullptr);
    }
    v.finish();
    const double draw_only = secs(Clock::now() - t0);
    fmt::print("gridsph view: {} particles at {}x{} on {}: {:.1f} frames/s with the upload of each frame, "
               "{:.1f} frames/s drawing only ({} frames each)\n",
               f.snap.size(), v.width(), v.height(), v.renderer_name(), opt.bench_frames / with_upload,
               opt.bench_frames / draw_only, opt.bench_frames);
  }
  return 0;
}

int interactive(const ReplayOptions& opt, RunFolder& rf, ColorField field) {
  Viewer v(opt.width, opt.height, "gridsph view: " + rf.title, true, rf.dim, rf.dx, rf.domain_lo, rf.domain_hi);
  ReplayControls rc;
  size_t shown = size_t(-1), cur = 0;
  double t_play = 0;
  auto t_last_reload = Clock::now(), t_prev = Clock::now(), t_fps = Clock::now();
  long long frames_in_second = 0;
  double fps = 0;
  bool first = true;
  for (;;) {
    v.window().wait_events(rc.playing ? 1.0 / 60 : 0.25);
    if (v.window().close_requested()) break;
    const auto now = Clock::now();
    const double dt = secs(now - t_prev);
    t_prev = now;
    if (secs(now - t_last_reload) > 1.0) {  // a run still going writes more frames
      t_last_reload = now;
      if (rf.reload()) v.mark_dirty();
    }
    if (rf.frames.empty()) {
      v.draw(info_for(rf, 0, fps), nullptr);
      continue;
    }
    if (first) {
      cur = std::isnan(opt.time) ? 0 : rf.nearest(opt.time);
      t_play = rf.frames[cur].time;
      if (cur != 0) v.show(rf.load(0));  // framing from the first frame
      first = false;
    }
    cur = std::min(cur, rf.frames.size() - 1);
    bool quit = false;
    for (auto a : v.take_actions()) {
      switch (a) {
        case Viewer::Action::toggle_pause: rc.playing = !rc.playing; break;
        case Viewer::Action::step:
          rc.playing = false;
          cur = std::min(cur + 1, rf.frames.size() - 1);
          t_play = rf.frames[cur].time;
          break;
        case Viewer::Action::step_back:
          rc.playing = false;
          cur = cur > 0 ? cur - 1 : 0;
          t_play = rf.frames[cur].time;
          break;
        case Viewer::Action::screenshot: {
          const auto path = (std::filesystem::path(rf.dir) / "screenshots" /
                             fmt::format("view_t{:.6f}.png", rf.frames[cur].time))
                                .string();
          v.save_png(path);
          fmt::print(stderr, "gridsph view: screenshot {}\n", path);
          break;
        }
        case Viewer::Action::quit: quit = true; break;
      }
    }
    if (quit) break;
    if (rc.step_back || rc.step_forward) {
      rc.playing = false;
      if (rc.step_back && cur > 0) --cur;
      if (rc.step_forward && cur + 1 < rf.frames.size()) ++cur;
      t_play = rf.frames[cur].time;
    } else if (rc.seek) {
      t_play = rc.t;
      cur = rf.nearest(t_play);
    } else if (rc.playing) {
      t_play += rc.speed * dt;
      if (t_play >= rf.frames.back().time) {
        t_play = rf.frames.back().time;
        rc.playing = false;
      }
      while (cur + 1 < rf.frames.size() && rf.frames[cur + 1].time <= t_play) ++cur;
    }
    rc.step_back = rc.step_forward = rc.seek = false;
    if (cur != shown) {
      v.show(rf.load(cur));
      if (field != v.field()) v.set_field(field);
      shown = cur;
    }
    field = v.field();
    rc.t_first = rf.frames.front().time;
    rc.t_last = rf.frames.back().time;
    rc.t = t_play;
    if (v.needs_redraw() || rc.playing || secs(now - t_fps) > 0.5) {
      v.draw(info_for(rf, cur, fps), &rc);
      ++frames_in_second;
    }
    if (secs(now - t_fps) >= 1.0) {
      fps = frames_in_second / secs(now - t_fps);
      frames_in_second = 0;
      t_fps = now;
    }
  }
  return 0;
}

}  // namespace

int run_replay(const ReplayOptions& opt) {
  ColorField field;
  try {
    field = parse_field(opt.color);
  } catch (const std::invalid_argument& e) {
    throw InputError("--color", 0, "--color", opt.color, e.what());
  }
  if (opt.width < 64 || opt.height < 64 || opt.width > 8192 || opt.height > 8192)
    throw InputError("--size", 0, "--size", fmt::format("{}x{}", opt.width, opt.height), "must lie in 64..8192 each way");
  RunFolder rf = open_run_folder(opt.dir, opt.mode);
  if (!opt.screenshot.empty()) return screenshot(opt, rf, field);
  return interactive(opt, rf, field);
}

}  // namespace gridsph::view

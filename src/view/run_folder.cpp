#include "view/run_folder.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "io/frame_files.hpp"

namespace fs = std::filesystem;

namespace gridsph::view {
namespace {

// A mode's run folder inside a compare folder: mode/ or, with --repeat, mode/rep1/.
std::string mode_dir(const fs::path& cmp, const std::string& mode) {
  for (const fs::path& p : {cmp / mode, cmp / mode / "rep1"})
    if (fs::exists(p / "case.toml")) return p.string();
  return {};
}

// The frame list, or none while it is being rewritten (it is replaced atomically, so only a
// foreign file fails).
std::vector<PvdWriter::Frame> read_frames(const std::string& dir) {
  try {
    return run_frame_list(dir);
  } catch (const std::runtime_error&) {
    return {};
  }
}

}  // namespace

RunFolder open_run_folder(const std::string& path, const std::string& mode) {
  const fs::path p(path);
  if (!fs::is_directory(p)) throw InputError(path, 0, "", "", "no such folder");
  RunFolder rf;
  std::string shown_mode;
  if (fs::exists(p / "compare.csv") || fs::exists(p / "compare.json")) {
    if (!mode.empty()) {
      rf.dir = mode_dir(p, mode);
      if (rf.dir.empty()) throw InputError(path, 0, "--mode", mode, "the compare folder holds no run of this mode");
      shown_mode = mode;
    } else {
      for (const char* m : {"grid", "gridf", "single", "double"})
        if (!(rf.dir = mode_dir(p, m)).empty()) {
          shown_mode = m;
          break;
        }
      if (rf.dir.empty()) throw InputError(path, 0, "", "", "the compare folder holds no run folder yet");
    }
    if (shown_mode != "double") rf.reference_dir = mode_dir(p, "double");
  } else {
    if (!mode.empty()) throw InputError(path, 0, "--mode", mode, "--mode is for compare folders (compare.csv)");
    if (!fs::exists(p / "case.toml"))
      throw InputError(path, 0, "", "", "not a gridsph run folder (no case.toml) nor a compare folder (no compare.csv)");
    rf.dir = p.string();
  }
  CaseConfig cfg;
  try {
    cfg = read_case_file((fs::path(rf.dir) / "case.toml").string());
  } catch (const InputError& e) {
    throw InputError(rf.dir, 0, "", "", std::string("cannot read its case.toml: ") + e.what());
  }
  rf.dim = cfg.dim;
  rf.dx = cfg.dx;
  for (int d = 0; d < 3; ++d) {
    rf.domain_lo[d] = d < cfg.dim ? cfg.domain.min[d] + cfg.origin[d] : 0;
    rf.domain_hi[d] = d < cfg.dim ? cfg.domain.max[d] + cfg.origin[d] : 0;
  }
  rf.title = shown_mode.empty() ? cfg.name : fmt::format("{} [{}]", cfg.name, shown_mode);
  rf.reload();
  return rf;
}

bool RunFolder::reload() {
  auto f = read_frames(dir);
  auto r = reference_dir.empty() ? std::vector<PvdWriter::Frame>{} : read_frames(reference_dir);
  auto same = [](const std::vector<PvdWriter::Frame>& a, const std::vector<PvdWriter::Frame>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i].time != b[i].time || a[i].file != b[i].file) return false;
    return true;
  };
  const bool changed = !same(f, frames) || !same(r, ref_frames);
  frames = std::move(f);
  ref_frames = std::move(r);
  return changed;
}

size_t RunFolder::nearest(double t) const {
  size_t best = 0;
  for (size_t i = 1; i < frames.size(); ++i)
    if (std::abs(frames[i].time - t) < std::abs(frames[best].time - t)) best = i;
  return best;
}

ViewFrame RunFolder::load(size_t i) const {
  ViewFrame vf;
  vf.snap = read_frame(frames.at(i).file, dim);
  vf.snap.t = frames[i].time;
  const double t = frames[i].time, tol = 1e-9 * std::max(1.0, std::abs(t));
  for (const auto& rf : ref_frames) {
    if (std::abs(rf.time - t) > tol) continue;
    const Snapshot ref = read_frame(rf.file, dim);
    std::vector<long long> at;  // id -> index in ref
    for (size_t k = 0; k < ref.size(); ++k) {
      if (ref.id[k] >= at.size()) at.resize(size_t(ref.id[k]) + 1, -1);
      at[ref.id[k]] = (long long)k;
    }
    vf.distance.assign(vf.snap.size(), 0.0);
    for (size_t k = 0; k < vf.snap.size(); ++k) {
      const uint32_t id = vf.snap.id[k];
      if (id >= at.size() || at[id] < 0) {
        vf.distance[k] = NAN;
        continue;
      }
      double s = 0;
      for (int d = 0; d < 3; ++d) {
        const double e = vf.snap.pos[3 * k + d] - ref.pos[3 * size_t(at[id]) + d];
        s += e * e;
      }
      vf.distance[k] = std::sqrt(s);
    }
    break;
  }
  return vf;
}

}  // namespace gridsph::view

#include "run/run_measures.hpp"

#include <chrono>
#include <cmath>

namespace fs = std::filesystem;

namespace gridsph {
namespace {

using Clock = std::chrono::steady_clock;
constexpr size_t kBlockRows = 4096;  // buffered rows of all measures before they are written anyway

}  // namespace

RunMeasures::RunMeasures(const fs::path& run_dir, const CaseConfig& cfg, const SolverSetup& whole, RunGroup& group)
    : dir_(run_dir / "measure"), group_(group), ms_(compile_measures(cfg, whole)), last_interval_(ms_.size(), -1),
      files_(ms_.size()), pending_(ms_.size()), kept_(ms_.size()) {}

void RunMeasures::start_new() {
  if (ms_.empty() || !group_.root()) return;
  fs::create_directories(dir_);
  for (size_t k = 0; k < ms_.size(); ++k) files_[k].open((dir_ / (ms_[k].common.name + ".csv")).string(), ms_[k].columns);
}

void RunMeasures::start_without_files(double t, double dt_prev) {
  // Every step in a new interval takes a row, so the last row before the checkpoint lies in the
  // interval of the step before it, t - dt_prev.
  for (size_t k = 0; k < ms_.size(); ++k)
    last_interval_[k] = dt_prev > 0 && ms_[k].common.every.steps == 0 ? interval(k, t - dt_prev) : -1;
}

void RunMeasures::continue_after(double t, double dt_prev) {
  if (ms_.empty()) return;
  std::vector<double> last(ms_.size(), -1e300);
  if (group_.root()) {
    fs::create_directories(dir_);
    const double keep_until = dt_prev > 0 ? t - 0.5 * dt_prev : -1.0;
    for (size_t k = 0; k < ms_.size(); ++k) {
      const std::string path = (dir_ / (ms_[k].common.name + ".csv")).string();
      files_[k].open_append(path, ms_[k].columns, keep_until, &last[k]);  // last[k] stays -1e300 without rows
    }
  }
  // Every process decides alike when a measure is due: the root's last rows, to all.
  last = group_.reduce(last, std::vector<RunGroup::Op>(last.size(), RunGroup::Op::max));
  for (size_t k = 0; k < ms_.size(); ++k) last_interval_[k] = last[k] > -1e299 ? interval(k, last[k]) : -1;
}

// The interval of `every` that t lies in (an output time that lands on a multiple of it opens the
// interval that starts there).
long long RunMeasures::interval(size_t k, double t) const {
  return (long long)std::floor(t / ms_[k].common.every.seconds + 1e-9);
}

bool RunMeasures::due(size_t k, double t, long long step) const {
  const MeasureEvery& e = ms_[k].common.every;
  if (e.steps > 0) return step % e.steps == 0;
  return interval(k, t) != last_interval_[k];
}

void RunMeasures::step(Solver& solver, double t, long long step) {
  if (ms_.empty()) return;
  due_.clear();
  for (size_t k = 0; k < ms_.size(); ++k)
    if (due(k, t, step)) due_.push_back(k);
  if (due_.empty()) return;
  const auto t0 = Clock::now();
  const MeasureBatch b = batch_of(ms_, due_);
  solver.measure(b.query, sums_);
  reduce(sums_);
  // The elevations' second pass, where the first one found their crossings (the same on every
  // process: from the reduced sums).
  MeasureQuery fine;
  std::vector<size_t> fine_at(due_.size(), 0);
  for (size_t i = 0; i < due_.size(); ++i) {
    fine_at[i] = fine.n_points();
    const std::vector<double> p = ms_[due_[i]].fine_points(sums_.points.data() + b.point_at[i] * kPointSums);
    fine.points.insert(fine.points.end(), p.begin(), p.end());
  }
  if (!fine.points.empty()) {
    solver.measure(fine, fine_sums_);
    reduce(fine_sums_);
  }
  for (size_t i = 0; i < due_.size(); ++i) {
    const size_t k = due_[i];
    if (ms_[k].common.every.steps == 0) last_interval_[k] = interval(k, t);
    if (!group_.root()) continue;
    std::vector<double> row = {t, double(step)};
    const std::vector<double> v =
        ms_[k].values(sums_.points.data() + b.point_at[i] * kPointSums, sums_.gates.data() + b.gate_at[i] * kGateSums,
                      sums_.parts.data() + b.part_at[i] * kPartSums, fine_sums_.points.data() + fine_at[i] * kPointSums);
    row.insert(row.end(), v.begin(), v.end());
    if (keep_) kept_[k].push_back(row);
    pending_[k].push_back(std::move(row));
    ++pending_rows_;
  }
  seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  if (pending_rows_ >= kBlockRows) flush();
}

void RunMeasures::reduce(MeasureSums& s) { reduce_sums(group_, s); }

// Exact over the processes: a point's sums are one process's (the others' are zeros), a gate's,
// a wall part's and the totals' sums are integers, and the maxima are maxima.
void reduce_sums(RunGroup& group, MeasureSums& s) {
  if (group.size() == 1) return;
  s.points = group.reduce(s.points, std::vector<RunGroup::Op>(s.points.size(), RunGroup::Op::sum));
  for (int64_t& g : s.gates) g = group.sum(g);
  for (int64_t& p : s.parts) p = group.sum(p);
  for (int64_t& t : s.totals) t = group.sum(t);
  if (!s.totals_max.empty())
    s.totals_max = group.reduce(s.totals_max, std::vector<RunGroup::Op>(s.totals_max.size(), RunGroup::Op::max));
}

void RunMeasures::flush() {
  if (pending_rows_ == 0) return;
  const auto t0 = Clock::now();
  for (size_t k = 0; k < ms_.size(); ++k) {
    if (!pending_[k].empty() && files_[k].is_open()) files_[k].rows(pending_[k]);
    pending_[k].clear();
  }
  pending_rows_ = 0;
  seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace gridsph

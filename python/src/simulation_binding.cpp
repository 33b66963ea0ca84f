// gridsph.Simulation's core (_gridsph.SimCore): a RunSession stepped from Python. The GIL is
// released while a pass of the time loop runs and taken back between passes, to let other Python
// threads run and to see Ctrl-C (PyErr_CheckSignals): an interrupt stops between two passes,
// where the state is exactly a checkpoint's, so the simulation can go on or be checkpointed.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "case_core.hpp"
#include "model/snapshot.hpp"
#include "run/run_session.hpp"


namespace gridsph::py {
namespace {

namespace pb = ::pybind11;

// A vector's storage handed to NumPy without a copy: the array owns it through a capsule.
template <class T>
pb::array_t<T> give(std::vector<T>&& v, std::vector<pb::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  pb::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return pb::array_t<T>(shape, owned->data(), free_it);
}

// 3 components per particle (as Snapshot keeps them) to dim.
pb::array_t<double> per_particle(const std::vector<double>& v3, size_t n, int dim) {
  std::vector<double> out(n * size_t(dim));
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) out[i * size_t(dim) + size_t(d)] = v3[i * 3 + size_t(d)];
  return give(std::move(out), {pb::ssize_t(n), pb::ssize_t(dim)});
}

pb::dict table(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows) {
  pb::dict d;
  for (size_t c = 0; c < columns.size(); ++c) {
    std::vector<double> col(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) col[r] = rows[r][c];
    d[pb::str(columns[c])] = give(std::move(col), {pb::ssize_t(rows.size())});
  }
  return d;
}

class SimCore {
 public:
  SimCore(const CaseConfig& cfg, const std::string& out, bool overwrite, const std::string& resume_from) {
    RunOptions opt;
    opt.out_dir = out;
    opt.overwrite = overwrite;
    opt.quiet = true;
    opt.progress_tty = false;
    opt.keep_measure_rows = true;
    opt.resume = !resume_from.empty();
    opt.resume_from = resume_from;
    s_ = std::make_unique<RunSession>(cfg, opt);
  }

  // Passes of the time loop until `max_steps` steps are done, the time reaches t_end (before
  // the case's end: the outputs due at the time it stops at are taken by the next pass) or the
  // run ends. Returns the steps done.
  long long advance(long long max_steps, double t_end) {
    Busy b(busy_);
    const bool to_end = !(t_end < s_->config().time.t_end);
    long long done = 0;
    while (!s_->ended() && done < max_steps && (to_end || s_->state().t < t_end)) {
      const long long before = s_->state().step;
      {
        pb::gil_scoped_release unlocked;
        s_->advance();
      }
      done += s_->state().step - before;
      if (PyErr_CheckSignals() != 0) {  // Ctrl-C: KeyboardInterrupt, between two passes
        if (!s_->options().out_dir.empty())
          s_->checkpoint((std::filesystem::path(s_->options().out_dir) / "checkpoint.bin").string());
        else
          s_->flush();
        throw pb::error_already_set();
      }
    }
    if (s_->ended() && !finished_) {
      result_ = s_->finish();
      finished_ = true;
    }
    return done;
  }

  pb::dict particles() {
    Busy b(busy_);
    Snapshot snap;
    s_->solver().snapshot(snap);
    const size_t n = snap.size();
    const int dim = s_->config().dim;
    pb::dict d;
    d["position"] = per_particle(snap.pos, n, dim);
    d["velocity"] = per_particle(snap.vel, n, dim);
    d["density"] = give(std::move(snap.rho), {pb::ssize_t(n)});
    d["pressure"] = give(std::move(snap.p), {pb::ssize_t(n)});
    d["id"] = give(std::move(snap.id), {pb::ssize_t(n)});
    d["type"] = give(std::move(snap.type), {pb::ssize_t(n)});
    d["n_fluid"] = snap.n_fluid;
    return d;
  }

  pb::dict gauges() {
    Busy b(busy_);
    return table(s_->outputs().gauge_columns(), s_->outputs().gauge_rows());
  }

  pb::dict measures() {
    Busy b(busy_);
    pb::dict d;
    const RunMeasures& m = s_->measures();
    for (size_t k = 0; k < m.size(); ++k) d[pb::str(m.name(k))] = table(m.columns(k), m.rows(k));
    return d;
  }

  // Rows of (n_fluid, dim) float64, C-contiguous (the Python side checks shape and dtype).
  void set_initial(std::optional<pb::array_t<double, pb::array::c_style>> pos,
                   std::optional<pb::array_t<double, pb::array::c_style>> vel) {
    Busy b(busy_);
    std::vector<double> p, v;
    if (pos) p.assign(pos->data(), pos->data() + pos->size());
    if (vel) v.assign(vel->data(), vel->data() + vel->size());
    s_->set_initial_fluid(pos ? &p : nullptr, vel ? &v : nullptr);
  }
  long long passes() const { return s_->passes(); }

  void checkpoint(const std::string& path) {
    Busy b(busy_);
    s_->checkpoint(path);
  }

  pb::dict result() const {
    pb::dict d;
    d["status"] = finished_ ? result_.status : std::string("running");
    d["message"] = result_.message;
    d["exit_code"] = result_.exit_code;
    return d;
  }

  double time() const { return s_->state().t; }
  long long steps() const { return s_->state().step; }
  double dt() const { return s_->state().dt_prev; }
  bool ended() const { return s_->ended(); }
  std::string backend() { return s_->solver().backend(); }
  std::string precision() { return s_->solver().precision(); }
  int threads() const { return s_->setup().threads; }
  std::string out() const { return s_->options().out_dir; }
  double t_end() const { return s_->config().time.t_end; }
  size_t n_fluid() { return s_->solver().n_fluid(); }
  size_t n_boundary() { return s_->solver().n_boundary(); }

 private:
  // One call at a time: another Python thread may call in while the GIL is released.
  struct Busy {
    explicit Busy(std::atomic<bool>& f) : f_(f) {
      if (f_.exchange(true)) throw std::runtime_error("the simulation is busy stepping in another thread");
    }
    ~Busy() { f_ = false; }
    std::atomic<bool>& f_;
  };

  std::unique_ptr<RunSession> s_;
  std::atomic<bool> busy_{false};
  bool finished_ = false;
  RunResult result_;
};

}  // namespace

void add_simulation(pb::module_& m) {
  pb::class_<SimCore>(m, "SimCore")
      .def(pb::init([](const CaseCore& c, const std::vector<std::string>& extra, const std::string& out, bool overwrite,
                       const std::string& resume_from) {
             return std::make_unique<SimCore>(c.with(extra), out, overwrite, resume_from);
           }),
           pb::arg("case"), pb::arg("extra"), pb::arg("out"), pb::arg("overwrite"), pb::arg("resume_from"))
      .def("advance", &SimCore::advance, pb::arg("max_steps") = std::numeric_limits<long long>::max(),
           pb::arg("t_end") = std::numeric_limits<double>::infinity())
      .def("particles", &SimCore::particles)
      .def("gauges", &SimCore::gauges)
      .def("measures", &SimCore::measures)
      .def("checkpoint", &SimCore::checkpoint)
      .def("set_initial", &SimCore::set_initial, pb::arg("position").none(true), pb::arg("velocity").none(true))
      .def_property_readonly("passes", &SimCore::passes)
      .def("result", &SimCore::result)
      .def_property_readonly("time", &SimCore::time)
      .def_property_readonly("steps", &SimCore::steps)
      .def_property_readonly("dt", &SimCore::dt)
      .def_property_readonly("ended", &SimCore::ended)
      .def_property_readonly("backend", &SimCore::backend)
      .def_property_readonly("precision", &SimCore::precision)
      .def_property_readonly("threads", &SimCore::threads)
      .def_property_readonly("out", &SimCore::out)
      .def_property_readonly("t_end", &SimCore::t_end)
      .def_property_readonly("n_fluid", &SimCore::n_fluid)
      .def_property_readonly("n_boundary", &SimCore::n_boundary);
}

}  // namespace gridsph::py

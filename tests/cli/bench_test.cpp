// `gridsph bench`: the dx search, the library results and the binary's --json line. Not a timed
// test: only keys, counts and positivity are checked, never a speed.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "case/particle_builder.hpp"
#include "case/reference_cases.hpp"
#include "core/precision.hpp"
#include "run/bench_runner.hpp"

namespace gridsph {
namespace {

CaseLoader builtin_loader() { return case_text_loader(default_case_toml(), "<builtin dam_break_2d>"); }
CaseConfig builtin() { return builtin_loader()({}); }

std::string run_capture(const std::string& cmd, int* rc) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    *rc = -1;
    return out;
  }
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  *rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

nlohmann::json last_line_json(const std::string& out) {
  std::string s = out;
  while (!s.empty() && s.back() == '\n') s.pop_back();
  const size_t nl = s.rfind('\n');
  return nlohmann::json::parse(nl == std::string::npos ? s : s.substr(nl + 1));
}

void expect_keys(const nlohmann::json& j) {
  for (const char* k : {"particles", "particles_fluid", "particles_boundary", "steps", "precision", "backend",
                        "threads", "dim", "seconds", "particle_steps_per_s", "fluid_particle_steps_per_s",
                        "phase_seconds", "bytes_per_particle", "dx", "h"})
    EXPECT_TRUE(j.contains(k)) << "missing key " << k << " in " << j.dump();
  for (const char* k : {"search", "density", "forces", "integrate"})
    EXPECT_TRUE(j["phase_seconds"].contains(k)) << "missing phase " << k;
  EXPECT_GT(j["particle_steps_per_s"].get<double>(), 0);
  EXPECT_GT(j["fluid_particle_steps_per_s"].get<double>(), 0);
  EXPECT_GT(j["bytes_per_particle"].get<double>(), 0);
  EXPECT_EQ(j["particles"].get<long>(), j["particles_fluid"].get<long>() + j["particles_boundary"].get<long>());
}

TEST(Bench, ScalesDxToTheRequestedCount) {
  const CaseConfig c = builtin();
  for (double target : {3000.0, 12000.0}) {
    const ScaledCase s = scale_case_to_particles(builtin_loader(), target);
    const double n = double(s.n_fluid + s.n_boundary);
    EXPECT_NEAR(n / target, 1.0, 0.05) << "target " << target;
    // The geometry is kept: only dx changed.
    EXPECT_EQ(s.cfg.fluid[0].max[0], c.fluid[0].max[0]);
    EXPECT_EQ(s.cfg.tank->inner.max[1], c.tank->inner.max[1]);
    const SolverSetup st = build_setup(s.cfg);
    EXPECT_EQ(st.n_fluid(), s.n_fluid);
  }
}

TEST(Bench, ReferenceLayoutMatchesDualSphysicsCount) {
  const CaseConfig c = reference_case("dsph2d");
  const SolverSetup s = build_setup(c);
  EXPECT_EQ(s.n_fluid(), 20000u);
  EXPECT_NEAR(double(s.n_fluid() + s.n_boundary()), 21001.0, 10.0);
  EXPECT_NEAR(s.physics.h / c.dx, 1.414, 1e-12);
  EXPECT_THROW(reference_case("nope"), std::invalid_argument);
}

TEST(Bench, LibraryRunsEveryModeInterleaved) {
  const ScaledCase s = scale_case_to_particles(builtin_loader(), 3000);
  BenchOptions opt;
  opt.precisions = {"double", "single", "grid", "gridf"};
  opt.steps = 5;
  opt.warmup = 2;
  opt.threads = 1;
  const auto rs = run_bench(s.cfg, opt);
  ASSERT_EQ(rs.size(), 4u);
  for (const auto& r : rs) {
    EXPECT_EQ(r.steps, 5);
    EXPECT_GT(r.seconds, 0);
    EXPECT_GT(r.sim_time, 0);
    EXPECT_EQ(r.threads, 1);
    expect_keys(bench_json(r));
  }
  const auto j = bench_json_all(rs);
  EXPECT_EQ(j["precision"], "all");
  EXPECT_EQ(j["modes"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["ratio_to_double"]["double"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["ratio_to_single"]["single"].get<double>(), 1.0);
}

TEST(Bench, BinaryPrintsOneJsonObjectLast) {
  int rc = 0;
  const std::string out =
      run_capture(std::string(GRIDSPH_BINARY) + " bench --particles 3000 --steps 5 --warmup 2 --threads 1 --json", &rc);
  ASSERT_EQ(rc, 0) << out;
  const auto j = last_line_json(out);
  expect_keys(j);
  EXPECT_EQ(j["steps"], 5);
  EXPECT_EQ(j["precision"], "double");
  EXPECT_EQ(j["backend"], "cpu");
  EXPECT_EQ(j["dim"], 2);
  EXPECT_NEAR(j["particles"].get<double>() / 3000.0, 1.0, 0.05);
  EXPECT_NE(out.find("particle-steps/s"), std::string::npos);
  // The CPU it ran on and the code path chosen for it, as the solver compiled it.
  ASSERT_TRUE(j.contains("cpu")) << j.dump();
  EXPECT_EQ(j["cpu"]["chunk_lanes"]["grid"], GridPolicy::cpu_lanes);
  EXPECT_EQ(j["cpu"]["chunk_lanes"]["double"], DoublePolicy::cpu_lanes);
  EXPECT_FALSE(j["cpu"]["code"].get<std::string>().empty());
  EXPECT_NE(out.find("\ncpu         "), std::string::npos) << out;
}

TEST(Bench, BinaryAllModesAndHFactor) {
  int rc = 0;
  const std::string out = run_capture(std::string(GRIDSPH_BINARY) +
                                          " bench --particles 3000 --steps 3 --warmup 1 --threads 1"
                                          " --precision all --h-factor 1.414 --json",
                                      &rc);
  ASSERT_EQ(rc, 0) << out;
  const auto j = last_line_json(out);
  ASSERT_EQ(j["modes"].size(), 4u);
  for (const auto& m : j["modes"]) expect_keys(m);
  EXPECT_NEAR(j["h"].get<double>() / j["dx"].get<double>(), 1.414, 1e-9);
  EXPECT_NE(out.find("time/double"), std::string::npos);
}

TEST(Bench, BinaryRejectsBadInput) {
  int rc = 0;
  run_capture(std::string(GRIDSPH_BINARY) + " bench --precision quad --particles 3000 --steps 1 2>&1", &rc);
  EXPECT_EQ(rc, 2);
  run_capture(std::string(GRIDSPH_BINARY) + " bench --reference nope 2>&1", &rc);
  EXPECT_EQ(rc, 2);
}

}  // namespace
}  // namespace gridsph

#pragma once
// What a run leaves behind besides frames and gauges: run.json (everything about the run, for
// scripts and for compare) and the one summary line on stderr.
#include <string>

#include <nlohmann/json.hpp>

#include "model/case_config.hpp"
#include "model/solver.hpp"
#include "run/run_loop.hpp"

namespace gridsph {

struct RunFacts {
  long long steps_this_run = 0;
  long long frames = 0;
  double output_seconds = 0;  // wall time spent writing frames and gauges
  double measure_seconds = 0;  // wall time spent taking and writing the [[measure.*]] tables
  bool resumed = false;
  nlohmann::json parallel;  // RunGroup::report(): ranks, blocks, exchange statistics
};

void write_run_json(const std::string& dir, const CaseConfig& cfg, const SolverSetup& setup, const Solver& solver,
                    const RunResult& res, const RunFacts& facts);

// "gridsph: completed N steps ..." or the failure; nothing when quiet and completed.
void print_run_summary(const RunResult& res, const RunFacts& facts, const std::string& dir, bool quiet);

}  // namespace gridsph

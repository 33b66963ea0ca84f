#pragma once
// What a run's speed depends on besides the case: the CPU it ran on and the code path the build
// chose for it. bench prints it and run.json records it, so that a figure can be traced to the
// machine and build it came from (docs/performance.md, "Grid against double per CPU").
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace gridsph {

struct CpuFacts {
  std::string model;   // /proc/cpuinfo's "model name" (a VM may shorten it: "AMD EPYC")
  std::string vendor;  // AuthenticAMD, GenuineIntel
  int family = 0, model_number = 0, stepping = 0;
  std::string family_name;  // e.g. "Zen 3", "Skylake-SP / Cascade Lake" (from family and model), or ""
  std::string code;         // the build's host code: its -march and the widest vector ISA it uses
  int lanes_double = 0, lanes_single = 0, lanes_grid = 0, lanes_gridf = 0;  // SIMD chunk widths
};

// Read from /proc/cpuinfo on the first call, then kept (empty fields where it is absent).
CpuFacts cpu_facts();
// One line for bench: "AMD EPYC (AuthenticAMD family 25 model 1: Zen 3); code -march=native, AVX2; chunk lanes ...".
std::string format_cpu_facts(const CpuFacts& f);
nlohmann::json cpu_facts_json(const CpuFacts& f);

}  // namespace gridsph

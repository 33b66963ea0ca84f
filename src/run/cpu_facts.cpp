#include "run/cpu_facts.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/precision.hpp"

#ifndef GRIDSPH_HOST_ARCH
#define GRIDSPH_HOST_ARCH "default"
#endif

namespace gridsph {
namespace {

// Server families by vendor, family and model (the public CPUID tables). Only a label for the
// reports: nothing in the solver depends on it.
std::string family_name(const std::string& vendor, int family, int model) {
  if (vendor == "AuthenticAMD") {
    if (family == 0x17) return model >= 0x30 ? "Zen 2" : "Zen / Zen+";
    if (family == 0x19) {
      if (model <= 0x0f || (model >= 0x20 && model <= 0x5f)) return "Zen 3";
      return "Zen 4";
    }
    if (family == 0x1a) return "Zen 5";
    return "";
  }
  if (vendor == "GenuineIntel" && family == 6) {
    switch (model) {
      case 0x3f: return "Haswell-EP";
      case 0x4f: return "Broadwell-EP";
      case 0x55: return "Skylake-SP / Cascade Lake";
      case 0x6a:
      case 0x6c: return "Ice Lake-SP";
      case 0x8f: return "Sapphire Rapids";
      case 0xcf: return "Emerald Rapids";
      case 0xad:
      case 0xae: return "Granite Rapids";
      case 0xaf: return "Sierra Forest";
      default: return "";
    }
  }
  return "";
}

std::string vector_isa() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX2__)
  return "AVX2";
#elif defined(__AVX__)
  return "AVX";
#elif defined(__SSE2__)
  return "SSE2";
#else
  return "scalar";
#endif
}

CpuFacts read_cpu_facts() {
  CpuFacts f;
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  auto value = [](const std::string& l) {
    const auto c = l.find(':');
    if (c == std::string::npos) return std::string();
    const auto b = l.find_first_not_of(" \t", c + 1);
    return b == std::string::npos ? std::string() : l.substr(b);
  };
  auto number = [&](const std::string& l) {
    try {
      return std::stoi(value(l));
    } catch (...) {
      return 0;
    }
  };
  while (std::getline(in, line)) {
    if (line.empty()) break;  // the first processor's block is enough
    if (line.rfind("model name", 0) == 0) f.model = value(line);
    else if (line.rfind("vendor_id", 0) == 0) f.vendor = value(line);
    else if (line.rfind("cpu family", 0) == 0) f.family = number(line);
    else if (line.rfind("model", 0) == 0 && line.rfind("model name", 0) != 0) f.model_number = number(line);
    else if (line.rfind("stepping", 0) == 0) f.stepping = number(line);
  }
  f.family_name = family_name(f.vendor, f.family, f.model_number);
  f.code = fmt::format("{}, {}", GRIDSPH_HOST_ARCH, vector_isa());
  f.lanes_double = DoublePolicy::cpu_lanes;
  f.lanes_single = SinglePolicy::cpu_lanes;
  f.lanes_grid = GridPolicy::cpu_lanes;
  f.lanes_gridf = GridFloatPolicy::cpu_lanes;
  return f;
}

}  // namespace

CpuFacts cpu_facts() {
  // The CPU does not change under a running process: read /proc/cpuinfo once, not per bench result.
  static const CpuFacts facts = read_cpu_facts();
  return facts;
}

std::string format_cpu_facts(const CpuFacts& f) {
  std::string id = f.vendor.empty() ? "" : fmt::format("{} family {} model {}", f.vendor, f.family, f.model_number);
  if (!f.family_name.empty()) id += ": " + f.family_name;
  return fmt::format("{}{}; code {}; chunk lanes double {}, single {}, grid {}, gridf {}",
                     f.model.empty() ? "unknown CPU" : f.model, id.empty() ? "" : " (" + id + ")", f.code,
                     f.lanes_double, f.lanes_single, f.lanes_grid, f.lanes_gridf);
}

nlohmann::json cpu_facts_json(const CpuFacts& f) {
  return {{"model", f.model},
          {"vendor", f.vendor},
          {"family", f.family},
          {"model_number", f.model_number},
          {"stepping", f.stepping},
          {"family_name", f.family_name},
          {"code", f.code},
          {"chunk_lanes", {{"double", f.lanes_double}, {"single", f.lanes_single}, {"grid", f.lanes_grid},
                           {"gridf", f.lanes_gridf}}}};
}

}  // namespace gridsph

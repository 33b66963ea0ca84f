// The case reader under a few thousand mutated versions of the shipped cases: deleted, duplicated
// and swapped lines, numbers replaced by nan, inf, huge, tiny, zero and negative values, values of
// the wrong type, truncated files and random bytes. Every one must end as an accepted case or an
// InputError (the program's exit 0 or 2), never another exception, a crash or a hang; accepted
// cases small enough to build are built. A sample goes through the program itself.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "case/case_geometry.hpp"
#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "support/source_files.hpp"

using gridsph::testing::source_file;

namespace gridsph {
namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

class Mutator {
 public:
  explicit Mutator(uint64_t seed) : rng_(seed) {}

  std::string mutate(const std::string& text) {
    auto lines = lines_of(text);
    const int kind = pick(8);
    if (lines.empty()) return text;
    switch (kind) {
      case 0: lines.erase(lines.begin() + long(pick(lines.size()))); break;
      case 1: {
        const size_t i = pick(lines.size());
        lines.insert(lines.begin() + long(i), lines[i]);
        break;
      }
      case 2: std::swap(lines[pick(lines.size())], lines[pick(lines.size())]); break;
      case 3: return replace_number(text, bad_numbers());
      case 4: return replace_value(text);
      case 5: return text.substr(0, pick(text.size()));
      case 6: {
        std::string s = text;
        const size_t at = pick(s.size());
        for (size_t k = 0, n = 1 + pick(8); k < n; ++k) s.insert(s.begin() + long(at), char(pick(256)));
        return s;
      }
      default: {  // several number mutations at once
        std::string s = text;
        for (int k = 0; k < 3; ++k) s = replace_number(s, bad_numbers());
        return s;
      }
    }
    return join(lines);
  }

 private:
  size_t pick(size_t n) { return n == 0 ? 0 : size_t(rng_() % n); }
  const std::vector<std::string>& bad_numbers() {
    static const std::vector<std::string> v = {"nan", "inf", "-inf", "1e308", "-1e308", "1e-308", "0", "-1",
                                               "-0.0", "1e30", "2147483648", "-2147483649", "1e9", "3", "0.5"};
    return v;
  }
  // Replaces the k-th number of the text by one of `with`.
  std::string replace_number(const std::string& s, const std::vector<std::string>& with) {
    static const std::regex num(R"([-+]?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)");
    std::vector<std::pair<size_t, size_t>> spans;
    for (auto it = std::sregex_iterator(s.begin(), s.end(), num); it != std::sregex_iterator(); ++it)
      spans.emplace_back(size_t(it->position()), size_t(it->length()));
    if (spans.empty()) return s;
    const auto [at, len] = spans[pick(spans.size())];
    return s.substr(0, at) + with[pick(with.size())] + s.substr(at + len);
  }
  // Replaces the value after a random "key = " by a value of another type.
  std::string replace_value(const std::string& s) {
    static const std::vector<std::string> values = {"\"text\"", "true", "[1, 2, 3]", "[]", "{ a = 1 }", "",
                                                    "[\"a\", 1]", "1979-05-27", "[[1, 2], [3, 4]]"};
    auto lines = lines_of(s);
    std::vector<size_t> with_eq;
    for (size_t i = 0; i < lines.size(); ++i)
      if (lines[i].find(" = ") != std::string::npos) with_eq.push_back(i);
    if (with_eq.empty()) return s;
    std::string& l = lines[with_eq[pick(with_eq.size())]];
    l = l.substr(0, l.find(" = ") + 3) + values[pick(values.size())];
    return join(lines);
  }
  std::mt19937_64 rng_;
};

std::vector<std::pair<std::string, std::string>> shipped_cases() {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& e : std::filesystem::directory_iterator(source_file("cases"))) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    v.emplace_back(e.path().filename().string(), ss.str());
  }
  return v;
}

enum class Outcome { accepted, refused, other };

// Read, and build when it is small enough: the program's `check`.
Outcome load(const std::string& text, const std::string& name, std::string* what) {
  try {
    const CaseConfig c = read_case_string(text, name);
    if (estimate_particle_count(c) < 2e5) build_setup(c);
    return Outcome::accepted;
  } catch (const InputError&) {
    return Outcome::refused;
  } catch (const std::exception& e) {
    *what = e.what();
    return Outcome::other;
  }
}

}  // namespace

TEST(CaseFuzz, MutatedShippedCasesAreAcceptedOrRefusedCleanly) {
  using Clock = std::chrono::steady_clock;
  const auto cases = shipped_cases();
  ASSERT_GE(cases.size(), 4u);
  Mutator m(0x5eed2026);
  int accepted = 0, refused = 0;
  double slowest = 0;
  const int per_case = 900;
  for (const auto& [name, text] : cases)
    for (int k = 0; k < per_case; ++k) {
      const std::string mutated = m.mutate(text);
      std::string what;
      const auto t0 = Clock::now();
      const Outcome o = load(mutated, name + "#" + std::to_string(k), &what);
      const double s = std::chrono::duration<double>(Clock::now() - t0).count();
      slowest = std::max(slowest, s);
      EXPECT_LT(s, 5.0) << name << " mutation " << k << " took " << s << " s:\n" << mutated;
      if (o == Outcome::other) {
        ADD_FAILURE() << name << " mutation " << k << " failed with a non-input error: " << what << "\n" << mutated;
      }
      (o == Outcome::accepted ? accepted : refused) += 1;
    }
  std::printf("%d mutations: %d accepted, %d refused with an input error; slowest %.3f s\n",
              int(cases.size()) * per_case, accepted, refused, slowest);
  EXPECT_GT(refused, 0);
  EXPECT_GT(accepted, 0);
}

// A sample through the program: exit 0 or 2, never a crash (a signal) or another code.
TEST(CaseFuzz, TheProgramExitsWith0Or2) {
  const auto cases = shipped_cases();
  Mutator m(77);
  const auto dir = std::filesystem::temp_directory_path() / "gridsph_fuzz";
  std::filesystem::create_directories(dir);
  for (int k = 0; k < 40; ++k) {
    const auto& [name, text] = cases[size_t(k) % cases.size()];
    const auto path = dir / ("m" + std::to_string(k) + ".toml");
    std::ofstream(path) << m.mutate(text);
    const std::string cmd = std::string("timeout 60 ") + GRIDSPH_BINARY + " check " + path.string() + " >/dev/null 2>&1";
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st)) << path;
    const int rc = WEXITSTATUS(st);
    EXPECT_TRUE(rc == 0 || rc == 2) << path << " exit " << rc;
  }
}

}  // namespace gridsph

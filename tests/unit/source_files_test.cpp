// tests/support/source_files.hpp's order: $GRIDSPH_SOURCE_DIR, else beside the running program
// (the carried bundle of scripts/gpu_carry.sh), else the source path compiled in. Each ctest test
// is its own process, so changing the environment here touches no other test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "support/source_files.hpp"

namespace fs = std::filesystem;
using gridsph::testing::source_file;

namespace {

// Restores GRIDSPH_SOURCE_DIR as it was when the test started.
struct SavedEnv {
  std::string value;
  bool had;
  SavedEnv() : had(std::getenv("GRIDSPH_SOURCE_DIR") != nullptr) {
    if (had) value = std::getenv("GRIDSPH_SOURCE_DIR");
  }
  ~SavedEnv() {
    if (had) setenv("GRIDSPH_SOURCE_DIR", value.c_str(), 1);
    else unsetenv("GRIDSPH_SOURCE_DIR");
  }
};

TEST(SourceFiles, EnvironmentFirstThenBesideTheProgramThenCompiledIn) {
  SavedEnv saved;
  setenv("GRIDSPH_SOURCE_DIR", "/elsewhere/src", 1);
  EXPECT_EQ(source_file("cases/dam_break_3d.toml"), "/elsewhere/src/cases/dam_break_3d.toml");

  unsetenv("GRIDSPH_SOURCE_DIR");
  EXPECT_EQ(source_file("cases/dam_break_3d.toml"),
            (fs::path(GRIDSPH_COMPILED_SOURCE_DIR) / "cases/dam_break_3d.toml").string());
  EXPECT_TRUE(fs::exists(source_file("cases/dam_break_3d.toml")));

  // A file beside the program wins over the compiled-in path.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const std::string rel = "gridsph_source_files_probe_" + std::to_string(::getpid()) + ".txt";
  const fs::path beside = exe.parent_path() / rel;
  std::ofstream(beside) << "probe\n";
  EXPECT_EQ(source_file(rel), beside.string());
  fs::remove(beside);
  EXPECT_EQ(source_file(rel), (fs::path(GRIDSPH_COMPILED_SOURCE_DIR) / rel).string());
}

}  // namespace

#include "support/source_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace gridsph::testing {

std::string source_file(const std::string& rel) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("GRIDSPH_SOURCE_DIR"); env && *env) return (fs::path(env) / rel).string();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path() / rel;
    if (fs::exists(beside, ec)) return beside.string();
  }
  return (fs::path(GRIDSPH_COMPILED_SOURCE_DIR) / rel).string();
}

}  // namespace gridsph::testing

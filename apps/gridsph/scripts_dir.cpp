#include "scripts_dir.hpp"

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace gridsph::app {

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string find_script(const std::string& name, std::vector<std::string>& tried) {
  std::vector<fs::path> dirs;
  if (const char* e = std::getenv("GRIDSPH_SCRIPTS_DIR")) dirs.emplace_back(e);
  dirs.push_back(fs::current_path() / "scripts");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe / ".." / ".." / "scripts");
    dirs.push_back(exe.parent_path() / ".." / "share" / "gridsph" / "scripts");
  }
  if (const char* e = std::getenv("GRIDSPH_SOURCE_DIR")) dirs.push_back(fs::path(e) / "scripts");
  for (const auto& d : dirs) {
    const fs::path p = (d / name).lexically_normal();
    tried.push_back(p.string());
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

}  // namespace gridsph::app

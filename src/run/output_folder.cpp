#include "run/output_folder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "case/input_error.hpp"

namespace fs = std::filesystem;

namespace gridsph {

namespace {
// Writes and removes a probe file: permissions, a read-only file system or a full disk show here
// rather than after the run has started.
void check_writable(const fs::path& dir, const std::string& flag) {
  const fs::path probe = dir / ".gridsph_write_probe";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  const int err = errno;
  if (!f || std::fputs("probe", f) < 0 || std::fclose(f) != 0)
    throw InputError(dir.string(), 0, flag, dir.string(),
                     std::string("the output folder cannot be written: ") + std::strerror(f ? errno : err));
  std::remove(probe.c_str());
}
}  // namespace

void prepare_output_folder(const std::string& dir_name, bool overwrite, bool resume) {
  const fs::path dir(dir_name);
  if (resume) {
    if (!fs::exists(dir / "checkpoint.bin"))
      throw InputError(dir_name, 0, "--resume", dir_name, "the folder holds no checkpoint.bin");
    check_writable(dir, "--resume");
    return;
  }
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!overwrite)
      throw InputError(dir_name, 0, "--out", dir_name,
                       "the output folder exists and is not empty (use --overwrite to replace it)");
    if (!fs::exists(dir / "case.toml") && !fs::exists(dir / "run.json"))
      throw InputError(dir_name, 0, "--out", dir_name, "refusing to overwrite a folder that is not a gridsph output folder");
    fs::remove_all(dir, ec);
    if (ec) throw InputError(dir_name, 0, "--out", dir_name, "cannot remove the previous run: " + ec.message());
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw InputError(dir_name, 0, "--out", dir_name, "cannot create the output folder: " + ec.message());
  check_writable(dir, "--out");
}

}  // namespace gridsph

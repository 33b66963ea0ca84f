#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace gridsph {

static std::runtime_error io_error(const std::string& what, const std::string& file) {
  return std::runtime_error(fmt::format("{} {}: {}", what, file, std::strerror(errno)));
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw io_error("cannot open for writing", tmp_);
}

AtomicFile::~AtomicFile() {
  if (f_) {  // not committed: drop the partial temporary
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::write(const void* data, size_t bytes) {
  if (!f_) throw std::runtime_error("write to a committed AtomicFile " + path_);
  if (bytes && std::fwrite(data, 1, bytes, f_) != bytes) throw io_error("cannot write", tmp_);
}

void AtomicFile::commit() {
  if (!f_) return;
  std::FILE* f = f_;
  f_ = nullptr;
  if (std::fclose(f) != 0) {  // fclose flushes; a full disk shows up here
    std::remove(tmp_.c_str());
    throw io_error("cannot write", tmp_);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    auto e = io_error("cannot rename " + tmp_ + " to", path_);
    std::remove(tmp_.c_str());
    throw e;
  }
}

void write_file_atomic(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

}  // namespace gridsph

#pragma once
// Files that never exist half-written: the content goes to path + ".tmp" and is renamed over
// `path` only once complete and closed. rename() within one directory is atomic on POSIX, so a
// reader (ParaView, a resumed run) sees either the old file or the new one, even after a crash.
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace gridsph {

// Streams into path + ".tmp"; commit() closes and renames. Destroyed without commit() (an
// exception on the way), the temporary is removed and `path` is left untouched.
// Every failure throws std::runtime_error naming the file and the errno text.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, size_t bytes);
  void write(std::string_view s) { write(s.data(), s.size()); }
  void commit();

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

// One-shot convenience around AtomicFile.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace gridsph

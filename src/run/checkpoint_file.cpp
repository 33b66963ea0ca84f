#include "run/checkpoint_file.hpp"

#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <sstream>

#include "case/input_error.hpp"
#include "io/atomic_file.hpp"

namespace gridsph {
namespace {

constexpr char kMagic[8] = {'G', 'R', 'I', 'D', 'S', 'P', 'H', 'C'};
constexpr char kMagicV1[8] = {'G', 'R', 'I', 'D', 'S', 'P', 'H', '1'};  // format 1 (before checksums)

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool take(std::istream& in, T& v) {
  return bool(in.read(reinterpret_cast<char*>(&v), sizeof v));
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::string merge_states(const std::vector<std::string>& states) {
  if (states.size() == 1) return states[0];
  struct Array {
    uint32_t size = 0;
    std::string bytes;
  };
  std::vector<Array> merged;
  for (size_t r = 0; r < states.size(); ++r) {
    const std::string& s = states[r];
    size_t at = 0, k = 0;
    while (at < s.size()) {
      uint64_t n = 0;
      uint32_t size = 0;
      if (at + 12 > s.size()) throw std::runtime_error("merge_states: a state ends inside an array header");
      std::memcpy(&n, s.data() + at, 8);
      std::memcpy(&size, s.data() + at + 8, 4);
      at += 12;
      if (at + n * size > s.size()) throw std::runtime_error("merge_states: a state ends inside an array");
      if (r == 0) merged.push_back({size, {}});
      if (k >= merged.size() || merged[k].size != size)
        throw std::runtime_error("merge_states: the processes' states have different layouts");
      merged[k].bytes.append(s, at, n * size);
      at += n * size;
      ++k;
    }
    if (k != merged.size()) throw std::runtime_error("merge_states: the processes' states have different layouts");
  }
  std::string out;
  for (const auto& a : merged) {
    const uint64_t n = a.size ? a.bytes.size() / a.size : 0;
    out.append(reinterpret_cast<const char*>(&n), 8);
    out.append(reinterpret_cast<const char*>(&a.size), 4);
    out += a.bytes;
  }
  return out;
}

void write_checkpoint(const std::string& path, const Solver& s, const LoopState& ls, RunGroup& group) {
  std::ostringstream mine(std::ios::binary);
  s.save_state(mine);
  const std::vector<std::string> states = group.gather(mine.str());
  if (!group.root()) return;
  std::ostringstream body(std::ios::binary);
  const std::string prec = s.precision();
  const uint32_t len = uint32_t(prec.size()), dim = uint32_t(s.dim());
  body.write(reinterpret_cast<const char*>(&len), 4);
  body.write(prec.data(), len);
  body.write(reinterpret_cast<const char*>(&dim), 4);
  for (double v : {ls.t, ls.dt_prev}) body.write(reinterpret_cast<const char*>(&v), 8);
  for (long long v : {ls.step, ls.next_out, ls.frames, ls.lost}) {
    const int64_t w = v;
    body.write(reinterpret_cast<const char*>(&w), 8);
  }
  body << merge_states(states);
  const std::string payload = body.str();
  std::string head(kMagic, 8);
  put(head, kCheckpointFormat);
  put(head, uint64_t(payload.size()));
  put(head, fnv1a64(payload.data(), payload.size()));
  AtomicFile f(path);
  f.write(head);
  f.write(payload);
  f.commit();
}

LoopState read_checkpoint(const std::string& path, Solver& s) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, "", "", "no checkpoint to resume from (cannot open the file)");
  char magic[8] = {};
  file.read(magic, 8);
  if (file && std::memcmp(magic, kMagicV1, 8) == 0)
    throw InputError(path, 0, "", "", fmt::format("the checkpoint has format 1, written by an older gridsph; this "
                                                  "program reads format {} (rerun the case)", kCheckpointFormat));
  if (!file || std::memcmp(magic, kMagic, 8) != 0) throw InputError(path, 0, "", "", "not a gridsph checkpoint");
  uint32_t version = 0;
  uint64_t length = 0, sum = 0;
  if (!take(file, version) || !take(file, length) || !take(file, sum))
    throw InputError(path, 0, "", "", "the checkpoint is truncated (its header is incomplete)");
  if (version != kCheckpointFormat)
    throw InputError(path, 0, "", "", fmt::format("the checkpoint has format {}; this program reads format {}",
                                                  version, kCheckpointFormat));
  std::string payload((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (payload.size() != length)
    throw InputError(path, 0, "", "",
                     fmt::format("the checkpoint is truncated or padded: {} bytes of payload where the header "
                                 "says {}", payload.size(), length));
  if (fnv1a64(payload.data(), payload.size()) != sum)
    throw InputError(path, 0, "", "", "the checkpoint is corrupted (its checksum does not match its content)");

  std::istringstream in(payload, std::ios::binary);
  uint32_t len = 0, dim = 0;
  take(in, len);
  if (len > 64) throw InputError(path, 0, "", "", "the checkpoint is corrupted (precision name)");
  std::string prec(len, '\0');
  in.read(prec.data(), len);
  take(in, dim);
  if (prec != s.precision() || int(dim) != s.dim())
    throw InputError(path, 0, "run.precision", prec,
                     fmt::format("the checkpoint was written in {} precision, {}D; the case asks for {}, {}D", prec,
                                 dim, s.precision(), s.dim()));
  LoopState ls;
  int64_t step = 0, next_out = 0, frames = 0, lost = 0;
  if (!take(in, ls.t) || !take(in, ls.dt_prev) || !take(in, step) || !take(in, next_out) || !take(in, frames) ||
      !take(in, lost))
    throw InputError(path, 0, "", "", "the checkpoint is truncated (loop state)");
  ls.step = step;
  ls.next_out = next_out;
  ls.frames = frames;
  ls.lost = lost;
  try {
    s.load_state(in);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", "", e.what());
  }
  return ls;
}

}  // namespace gridsph

// Which addresses are host memory of this process: the mappings of /proc/self/maps, read once and
// read again only when the copy may be stale: a probe (msync, which fails with ENOMEM on unmapped
// pages) disagrees with it, or it denies access. A value that is no address costs no reread.
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

#include "device_state.hpp"

// The AddressSanitizer interface, when the program is linked with it (weak: null otherwise).
extern "C" void __asan_get_shadow_mapping(size_t* shadow_scale, size_t* shadow_offset) __attribute__((weak));

namespace gridsph_emu::detail {
namespace {

struct Mapping {
  uintptr_t begin, end;
  bool read, write;
};

std::vector<Mapping>& mappings() {
  static auto* m = new std::vector<Mapping>();  // never destroyed, as the Device
  return *m;
}

void reload() {
  std::string text;
  const int fd = ::open("/proc/self/maps", O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    char buf[1 << 16];
    for (ssize_t r; (r = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, size_t(r));
    ::close(fd);
  }
  auto& maps = mappings();
  maps.clear();
  const char* s = text.c_str();
  while (*s) {  // lines "begin-end perms offset dev inode path"
    char* e = nullptr;
    Mapping m{};
    m.begin = uintptr_t(std::strtoull(s, &e, 16));
    if (*e == '-') m.end = uintptr_t(std::strtoull(e + 1, &e, 16));
    if (*e == ' ' && e[1] && e[2]) {
      m.read = e[1] == 'r';
      m.write = e[2] == 'w';
      if (m.end > m.begin) maps.push_back(m);
    }
    while (*s && *s != '\n') ++s;
    if (*s) ++s;
  }
  std::sort(maps.begin(), maps.end(), [](const Mapping& a, const Mapping& b) { return a.begin < b.begin; });
}

const Mapping* lookup(uintptr_t p) {
  const auto& maps = mappings();
  auto it = std::upper_bound(maps.begin(), maps.end(), p, [](uintptr_t v, const Mapping& m) { return v < m.begin; });
  if (it == maps.begin()) return nullptr;
  --it;
  return p < it->end ? &*it : nullptr;
}

bool probe_mapped(uintptr_t p) {
  static const uintptr_t page = uintptr_t(sysconf(_SC_PAGESIZE));
  return msync(reinterpret_cast<void*>(p & ~(page - 1)), size_t(page), MS_ASYNC) == 0 || errno != ENOMEM;
}

// AddressSanitizer's shadow memory spans terabytes of readable mappings; integers that fall in it
// (two packed ints, say) are no host pointers a program could hold.
bool in_sanitizer_shadow(uintptr_t p) {
  static const auto range = [] {
    struct {
      uintptr_t begin = 0, end = 0;
    } r;
    if (__asan_get_shadow_mapping) {
      size_t scale = 0, offset = 0;
      __asan_get_shadow_mapping(&scale, &offset);
      r.begin = offset;
      r.end = offset + (uintptr_t(0x7fffffffffff) >> scale) + 1;  // shadow of the whole user space
    }
    return r;
  }();
  return p >= range.begin && p < range.end;
}

bool allows(const Mapping* m, bool write) { return m != nullptr && (write ? m->write : m->read); }

bool address_mapped(uintptr_t p, bool write) {
  if (in_sanitizer_shadow(p)) return false;
  const Mapping* m = lookup(p);
  // The copy is stale when the probe disagrees on whether p is mapped, and may be when it denies
  // access (allocators reserve inaccessible ranges and open them later, ASan's among them).
  if ((m != nullptr) != probe_mapped(p) || !allows(m, write)) {
    reload();
    m = lookup(p);
  }
  return allows(m, write);
}

}  // namespace

bool host_range_mapped(uintptr_t p, size_t bytes, bool write) {
  if (mappings().empty()) reload();
  return address_mapped(p, write) && (bytes <= 1 || address_mapped(p + bytes - 1, write));
}

}  // namespace gridsph_emu::detail

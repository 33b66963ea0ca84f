#pragma once
// gridsph_emu::launch: the emulated device's `kernel<<<grid, block, shared_bytes, stream>>>(args...)`.
//
// The arguments are converted to the kernel's parameter types once, as CUDA copies them into the
// launch's parameter buffer; every trivially copyable parameter is then handed to the runtime as
// its 8-byte words, which are checked for host pointers before anything runs. The grid itself is
// run by the runtime (OpenMP over blocks, shuffled block and thread order), calling back into
// the kernel through one type-erased function per CUDA thread.
#include <array>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gridsph_emu/runtime_types.hpp"

namespace gridsph_emu {
namespace detail {

// One 8-byte-aligned word of a kernel parameter: parameter index, byte offset in it, its value.
struct ArgWord {
  unsigned arg;
  unsigned offset;
  std::uint64_t value;
};

// Checks the configuration and the argument words, then runs `thread_body(ctx)` once per CUDA
// thread with the index variables set. Returns the launch's error (also the last error).
cudaError_t launch_erased(const char* name, dim3 grid, dim3 block, size_t shared_bytes, cudaStream_t stream,
                          const ArgWord* words, size_t nwords, void (*thread_body)(const void*), const void* ctx);

template <class T>
constexpr size_t words_of() {
  return std::is_trivially_copyable_v<T> ? sizeof(T) / 8 : 0;
}

// Appends the words of one parameter. Padding is zeroed first, so stale bytes in the holes of a
// struct (the 4 bytes after an `int n` before a pointer) cannot pose as a pointer.
template <class T>
void collect_words(T& v, unsigned arg, ArgWord*& out) {
  if constexpr (std::is_trivially_copyable_v<T>) {
#if __has_builtin(__builtin_clear_padding)
    __builtin_clear_padding(&v);
#endif
    const auto* bytes = reinterpret_cast<const unsigned char*>(&v);
    for (size_t off = 0; off + 8 <= sizeof(T); off += 8) {
      std::uint64_t w;
      std::memcpy(&w, bytes + off, 8);
      *out++ = ArgWord{arg, unsigned(off), w};
    }
  }
}

template <class Kernel, class Tuple>
struct KernelCall {
  Kernel kernel;
  const Tuple* params;
  // Each CUDA thread gets its own copy of the parameters, as each GPU thread reads its own.
  static void run(const void* self) {
    const auto* c = static_cast<const KernelCall*>(self);
    std::apply(c->kernel, *c->params);
  }
};

}  // namespace detail

template <class... Params, class... Args>
cudaError_t launch(const char* name, void (*kernel)(Params...), dim3 grid, dim3 block, size_t shared_bytes,
                   cudaStream_t stream, Args&&... args) {
  static_assert(sizeof...(Params) == sizeof...(Args), "gridsph_emu::launch: wrong number of kernel arguments");
  static_assert((!std::is_reference_v<Params> && ...),
                "gridsph_emu::launch: kernel parameters must be values (CUDA copies them to the device)");
  using Tuple = std::tuple<Params...>;
  Tuple params(std::forward<Args>(args)...);

  constexpr size_t nwords = (size_t(0) + ... + detail::words_of<Params>());
  std::array<detail::ArgWord, (nwords > 0 ? nwords : 1)> words{};
  detail::ArgWord* out = words.data();
  unsigned index = 0;
  std::apply([&](auto&... p) { (detail::collect_words(p, index++, out), ...); }, params);

  using Call = detail::KernelCall<void (*)(Params...), Tuple>;
  const Call call{kernel, &params};
  return detail::launch_erased(name, grid, block, shared_bytes, stream, words.data(), nwords, &Call::run, &call);
}

}  // namespace gridsph_emu

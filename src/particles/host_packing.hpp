#pragma once
// PackedParticles (particles/halo_store.hpp) to and from host arrays laid out by the field list:
// the CPU backend's halo store, and the staging side of any other. One visitor writes and reads
// the layout, so both ends of a message agree on it by construction.
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "core/particle_fields.hpp"
#include "particles/halo_store.hpp"
#include "particles/particle_arrays.hpp"

namespace gridsph {

// out <- the fields with any of `flags` of the particles idx[0 .. n).
template <class Arrays>
void pack_host(const Arrays& a, const int32_t* idx, size_t n, unsigned flags, PackedParticles& out) {
  out.flags = flags;
  out.count = n;
  out.bytes.clear();
  Arrays::visit(
      [&](auto tag, const auto& vec) {
        if (!(tag.flags & flags)) return;
        using T = typename std::decay_t<decltype(vec)>::value_type;
        const size_t at = out.bytes.size();
        out.bytes.resize(at + n * sizeof(T));
        unsigned char* dst = out.bytes.data() + at;
        for (size_t k = 0; k < n; ++k) std::memcpy(dst + k * sizeof(T), &vec[size_t(idx[k])], sizeof(T));
      },
      a);
}

// The particles idx[0 .. in.count) <- in (its fields only).
template <class Arrays>
void unpack_host(Arrays& a, const int32_t* idx, const PackedParticles& in) {
  size_t at = 0;
  Arrays::visit(
      [&](auto tag, auto& vec) {
        if (!(tag.flags & in.flags)) return;
        using T = typename std::decay_t<decltype(vec)>::value_type;
        const unsigned char* src = in.bytes.data() + at;
        for (size_t k = 0; k < in.count; ++k) std::memcpy(&vec[size_t(idx[k])], src + k * sizeof(T), sizeof(T));
        at += in.count * sizeof(T);
      },
      a);
}

// Keeps the particles keep[0 .. n) in that order (every field).
template <class Arrays>
void compact_host(Arrays& a, const std::vector<int32_t>& keep) {
  Arrays::visit(
      [&](auto, auto& vec) {
        std::remove_reference_t<decltype(vec)> out(keep.size());
        for (size_t k = 0; k < keep.size(); ++k) out[k] = vec[size_t(keep[k])];
        vec.swap(out);
      },
      a);
}

}  // namespace gridsph

#pragma once
// Owning structure-of-arrays storage of the particle sets, laid out by the field list
// (core/particle_fields.hpp) over any buffer type with data(), size(), resize() and swap():
// std::vector on the host, DeviceBuffer on a GPU. One template serves the CPU backend's live
// arrays, every backend's host staging copy and the CUDA backend's device mirror, so a field is
// added to all of them by its one line in the list.
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/particle_fields.hpp"
#include "core/particle_view.hpp"

namespace gridsph {

template <class T>
using HostVector = std::vector<T>;

// Every component of every present field, resized to n. `only`: restrict to fields having all of
// these flags (0: all fields).
template <class Arrays>
void resize_fields(Arrays& a, size_t n, unsigned only = 0) {
  a.visit(
      [n, only](auto tag, auto& buf) {
        if ((tag.flags & only) == only) buf.resize(n);
      },
      a);
}

template <class P, int D, template <class> class Buffer>
struct FluidArrays {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  using View = FluidView<P, D>;
#define GRIDSPH_MEMBER(name, type, vector, flags) FieldSlot<Buffer<type>, vector, D> name;
  GRIDSPH_FLUID_FIELDS(GRIDSPH_MEMBER)
#undef GRIDSPH_MEMBER

  template <class Fn, class... Objs>
  static void visit(Fn&& fn, Objs&... objs) {
    for_each_fluid_field<P, D>(fn, objs...);
  }
  size_t size() const { return id.size(); }
  View view() const {
    View v;
    v.n = int(size());
    for_each_fluid_field<P, D>([](auto, auto& ptr, auto& buf) { ptr = buf.data(); }, v,
                               const_cast<FluidArrays&>(*this));
    return v;
  }
  // Swaps the fields with all of `flags` with o's (the reorder's shadow copy).
  void swap_fields(FluidArrays& o, unsigned flags) {
    visit(
        [flags](auto tag, auto& a, auto& b) {
          if ((tag.flags & flags) == flags) a.swap(b);
        },
        *this, o);
  }
  // Bytes per particle of the fields with all of `flags`.
  static double bytes_per_particle(unsigned flags = 0) {
    double bytes = 0;
    FluidArrays probe;
    visit(
        [&bytes, flags](auto tag, auto& buf) {
          if ((tag.flags & flags) == flags) bytes += sizeof(typename std::decay_t<decltype(buf)>::value_type);
        },
        probe);
    return bytes;
  }
};

template <class P, int D, template <class> class Buffer>
struct BoundaryArrays {
  using Real = typename P::Real;
  using Vel = typename P::Vel;
  using Coord = typename P::Coord;
  using View = BoundaryView<P, D>;
#define GRIDSPH_MEMBER(name, type, vector, flags) FieldSlot<Buffer<type>, vector, D> name;
  GRIDSPH_BOUNDARY_FIELDS(GRIDSPH_MEMBER)
#undef GRIDSPH_MEMBER

  template <class Fn, class... Objs>
  static void visit(Fn&& fn, Objs&... objs) {
    for_each_boundary_field<P, D>(fn, objs...);
  }
  size_t size() const { return id.size(); }
  View view() const {
    View v;
    v.n = int(size());
    for_each_boundary_field<P, D>([](auto, auto& ptr, auto& buf) { ptr = buf.data(); },
                                  v, const_cast<BoundaryArrays&>(*this));
    return v;
  }
  static double bytes_per_particle(unsigned flags = 0) {
    double bytes = 0;
    BoundaryArrays probe;
    visit(
        [&bytes, flags](auto tag, auto& buf) {
          if ((tag.flags & flags) == flags) bytes += sizeof(typename std::decay_t<decltype(buf)>::value_type);
        },
        probe);
    return bytes;
  }
};

}  // namespace gridsph

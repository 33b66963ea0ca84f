#pragma once
// The one list of particle fields. Every place that stores, moves or saves particles expands it:
// the views the physics reads (particle_view.hpp), host storage and the device mirror
// (particles/particle_arrays.hpp), the reorder by cell, checkpoints, uploads and downloads, and the
// byte counts. Adding a field is one line here (model: Cabana's AoSoA member types).
//
// An entry is X(name, type, vector, flags):
//   type    the element type: Coord, Vel or Real of the precision policy (the expansion site defines
//           these names), or a fixed type
//   vector  true: one array per axis (name[d], d < D); false: one array
//   flags   what the field takes part in (FieldFlag below)
#include <cstdint>

#include "hd.hpp"

namespace gridsph {

enum FieldFlag : unsigned {
  kPermuted = 1u,   // carried through the reorder by cell (others are recomputed every step)
  kSaved = 2u,      // part of the exact state in a checkpoint
  kSnapshot = 4u,   // read for frames and gauges
  kCellRelative = 8u,  // stored only by cell-relative policies (P::cell_relative); absent otherwise
  kHalo = 16u,      // sent when a ghost is made for a neighbouring process: what the density pass
                    // reads of it (position) and what orders it (id)
  kRefresh = 32u,   // sent again after the density pass: what the force pass reads of a neighbour
                    // that the density pass changed (density, pressure; velocity, after the first
                    // half kick). The pressure is sent, not recomputed: the compiler may contract
                    // the EOS's product and subtraction into an FMA in one loop and not in another,
                    // and a ghost must carry its owner's bits.
};

// Moving fluid particles.
#define GRIDSPH_FLUID_FIELDS(X)                                                    \
  X(x, Coord, true, kPermuted | kSaved | kSnapshot | kHalo)                        \
  X(cell, int32_t, true, kPermuted | kSaved | kSnapshot | kCellRelative | kHalo)   \
  X(v, Vel, true, kPermuted | kSaved | kSnapshot | kRefresh)                       \
  X(a, Real, true, kPermuted | kSaved)                                             \
  X(rho, Real, false, kSaved | kSnapshot | kRefresh)                               \
  X(p, Real, false, kSaved | kSnapshot | kRefresh)                                 \
  X(dtc, Real, false, kSaved)                                                      \
  X(lin, int32_t, false, kPermuted | kSaved)                                       \
  X(id, uint32_t, false, kPermuted | kSaved | kSnapshot | kHalo)                   \
  X(ghost, uint8_t, false, kPermuted | kSnapshot)

// Fixed boundary particles (sorted by cell once). rho and p are the wall's own density and
// pressure under dynamic boundary conditions (scheme.walls = "dbc": rho is state, p follows from
// it every evaluation; "mdbc": both from the ghost node every evaluation); the repulsive walls
// leave them at rho0 and 0. normal is the vector from the particle to the nearest point of the wall's
// face (mDBC's ghost node lies at x + 2 normal), from the case geometry; v the velocity mDBC gives the
// wall particle (0 otherwise).
#define GRIDSPH_BOUNDARY_FIELDS(X)                                   \
  X(x, Coord, true, kSaved | kSnapshot | kHalo)                      \
  X(cell, int32_t, true, kSaved | kSnapshot | kCellRelative | kHalo) \
  X(lin, int32_t, false, kSaved)                                     \
  X(id, uint32_t, false, kSaved | kSnapshot | kHalo)                 \
  X(rho, Real, false, kSaved | kSnapshot)                            \
  X(p, Real, false, kSnapshot)                                       \
  X(normal, Real, true, kSaved | kSnapshot)                          \
  X(v, Vel, true, kSnapshot)

// The member type of a field: T[D] for a vector field, T for a scalar one (T is a pointer in a
// view, an array in storage).
template <class T, bool Vector, int D>
struct FieldSlotOf {
  using type = T[D];
};
template <class T, int D>
struct FieldSlotOf<T, false, D> {
  using type = T;
};
template <class T, bool Vector, int D>
using FieldSlot = typename FieldSlotOf<T, Vector, D>::type;

// What a visitor learns of the field it is called for: its flags at compile time, its name and
// the axis (-1 for a scalar field).
template <unsigned Flags>
struct FieldTag {
  static constexpr unsigned flags = Flags;
  const char* name;
  int axis;
};

namespace detail {
// Calls fn(tag, member...) once per component of one field of every object, or not at all when
// the policy does not store it.
GRIDSPH_HD_CALLS_FUNCTOR
template <unsigned Flags, bool Vector, int D, bool CellRelative, class Fn, class... Members>
GRIDSPH_HD void visit_field(const char* name, Fn& fn, Members&... members) {
  if constexpr ((Flags & kCellRelative) && !CellRelative) {
    return;
  } else if constexpr (Vector) {
    for (int d = 0; d < D; ++d) fn(FieldTag<Flags>{name, d}, members[d]...);
  } else {
    fn(FieldTag<Flags>{name, -1}, members...);
  }
}
}  // namespace detail

// fn(tag, objs.field[...]...) for every component of every fluid field that policy P stores, in
// the list's order, on any objects laid out by the list (views, host or device arrays).
GRIDSPH_HD_CALLS_FUNCTOR
template <class P, int D, class Fn, class... Objs>
GRIDSPH_HD void for_each_fluid_field(Fn&& fn, Objs&... objs) {
#define GRIDSPH_VISIT(name, type, vector, flags) \
  detail::visit_field<flags, vector, D, P::cell_relative>(#name, fn, objs.name...);
  GRIDSPH_FLUID_FIELDS(GRIDSPH_VISIT)
#undef GRIDSPH_VISIT
}

GRIDSPH_HD_CALLS_FUNCTOR
template <class P, int D, class Fn, class... Objs>
GRIDSPH_HD void for_each_boundary_field(Fn&& fn, Objs&... objs) {
#define GRIDSPH_VISIT(name, type, vector, flags) \
  detail::visit_field<flags, vector, D, P::cell_relative>(#name, fn, objs.name...);
  GRIDSPH_BOUNDARY_FIELDS(GRIDSPH_VISIT)
#undef GRIDSPH_VISIT
}

}  // namespace gridsph

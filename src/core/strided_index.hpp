#pragma once
// The offset of item i in an array of `per` values per item (3 doubles of a staged position, 4
// floats of a vertex), computed in 64 bits. Particle indices are int, but int products such as
// 4 * i overflow from i = 2^31 / 4 (5.4e8 particles), which an H200 could hold; the index itself
// stays int (a count above 2^31 does not fit in memory). Host and device alike.
#include <cstddef>

#include "core/hd.hpp"

namespace gridsph {

GRIDSPH_HD size_t strided(int i, int per) { return size_t(i) * size_t(per); }

}  // namespace gridsph

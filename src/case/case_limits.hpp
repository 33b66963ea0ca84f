#pragma once
// What a precision mode can represent, checked when a case is loaded so that a case no mode can
// run is refused with exit 2 instead of failing in its first steps:
//   - positions: the spacing of representable values at the case's largest coordinate must be at
//     most dx / 10 in the mode's position type (float for single; double for double, and for the
//     grid modes, whose cell-relative offsets are formed from the case's double coordinates);
//   - the search grid: at most 2^31 - 2 cells in all (cell indices and the linear index are 32-bit
//     integers counted from the domain's lower corner, whatever the origin).
#include <string>

#include "model/case_config.hpp"

namespace gridsph {

// Largest |coordinate| of the case (its domain, translated by case.origin) [m].
double case_coordinate_extent(const CaseConfig& c);

// The largest |coordinate| at which `mode` still resolves dx / 10.
double largest_coordinate_for(const std::string& mode, double dx);

// Throws InputError naming case.origin (or the domain) and the limit of every mode when `mode`
// cannot represent the case.
void check_mode_represents_case(const CaseConfig& c, const std::string& mode);

// Search cells the domain needs, per axis and in all (as doubles, so that nothing overflows).
double search_cell_count(const CaseConfig& c, double* per_axis = nullptr);

}  // namespace gridsph

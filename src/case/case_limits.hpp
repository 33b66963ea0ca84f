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

// The edge of a search cell: the kernel's support (2h or 3h) with the margin. With a periodic
// axis, widened to the nearest size that divides that axis' length into whole cells (the period
// must be a whole number of cells; check_periodic then requires it of every periodic axis).
double search_cell_size(const CaseConfig& c);
// Cells along axis d for that size: ceil(L / cell), at least 1; a periodic axis' whole number.
int search_cells_on(const CaseConfig& c, int d, double cell);

// Search cells the domain needs, per axis and in all (as doubles, so that nothing overflows).
double search_cell_count(const CaseConfig& c, double* per_axis = nullptr);

// What a periodic axis asks of the case (the reason, empty when it is fine): the axis' length is
// a whole number of dx (the lattice continues across the wrap) and of search cells (at least 3,
// so that a cell's neighbours across the wrap are other cells), no tank (its walls cross the
// axis), the repulsive walls (a dynamic wall's image would need its state from the other end,
// which the exchange does not send yet).
std::string periodic_problem(const CaseConfig& c, int d);

}  // namespace gridsph

// The size field of tetrahedralize (TetOptions::size_field, docs/tetrahedralization.md "Size field"): target
// edge lengths that grow with the distance from the marked faces (size_field.cpp). Internal.
//
// TetGen 1.5 takes sizes through its -m switch on the points of the input and of a background mesh: a point
// it inserts gets the size interpolated in the background tetrahedron that holds it, and a tetrahedron whose
// circumradius exceeds the size at one of its corners is split (tetgenmesh::checktet4split). Sizes on the
// input points alone would not do: interpolated between surface points they cannot grow away from them.
#pragma once

#include <vector>

#include <tetgen.h>

#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tetrahedralization/tet_plc.h"

namespace gamer {

// The sizes (edge lengths) of the PLC's vertices that are sources of opt.size_field, +infinity for the
// others; empty without a size field. The sources are the vertices of the marked faces (of all faces when
// none is marked); each gets surface_size, or when that is empty the mean length of its PLC edges, capped at
// max_size.
std::vector<double> size_field_sources(const Plc& plc, const TetOptions& opt);

// TetGen on `in` (fill_tetgenio of the PLC) with the parsed switches `b`. With a size field (b's switches
// hold m): first a background mesh of the same PLC (refined to a loose radius-edge bound so that it has
// interior points to carry the grading), the graded sizes on its points (size_field.cpp), then the run with
// them. Throws what TetGen throws (int codes).
void run_tetgen(tetgenbehavior& b, tetgenio& in, tetgenio& out, const TetOptions& opt,
                const std::vector<double>& sources);

}  // namespace gamer

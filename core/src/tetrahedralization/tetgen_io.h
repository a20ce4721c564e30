// Conversions between the PLC / TetResult and TetGen's tetgenio (tetgen_io.cpp). Internal.
#pragma once

#include <array>
#include <chrono>

#include <tetgen.h>

#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tetrahedralization/tet_plc.h"

namespace gamer {

void fill_tetgenio(const Plc& plc, tetgenio& in);
// Cell c with positive orientation (corners 2 and 3 swapped when TetGen's is negative).
Tetrahedron oriented_cell(const tetgenio& out, int c);
// The six midside nodes of a 10-node cell in the edge order of TetResult::edge_nodes.
std::array<Index, 6> edge_nodes_of(const tetgenio& out, int c, const Tetrahedron& cell);
int cell_marker(const tetgenio& out, int c);
// The result of an in-process run (TetOptions::isolate off).
void convert_in_process(const tetgenio& out, TetResult& r);

// Wall-clock timing of the phases the stats report.
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace gamer

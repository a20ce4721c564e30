#pragma once
// Internal check of tetrahedralize's input (not installed): a domain must enclose a volume.
#include <string>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer::detail {

// Throws MeshError when `surface` is closed (every edge, by vertex index, in exactly two faces) but
// encloses no volume: flat or collapsed, e.g. a Blender object scaled to 0 along an axis. Without
// this check such a surface fails later as "face 0 is degenerate" or "self-intersecting", which
// does not say what is wrong. `what` names the domain ("domain 0"). Open surfaces pass (their
// "not closed" error says more), and so do surfaces with non-finite vertices or indices out of range.
void check_encloses_volume(const SurfaceArrays& surface, const std::string& what);

}  // namespace gamer::detail

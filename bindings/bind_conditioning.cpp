#include "bind.h"

namespace gamer::bindings {
// Filled in by the conditioning work; kept so module.cpp has one fixed list of areas.
void bind_conditioning(pybind11::module_& m) { bind_coarsening(m); }
}  // namespace gamer::bindings

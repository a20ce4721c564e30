#include "bind.h"

namespace gamer::bindings {
// Filled in by the io work; kept so module.cpp has one fixed list of areas.
void bind_io(pybind11::module_& /*m*/) {}
}  // namespace gamer::bindings

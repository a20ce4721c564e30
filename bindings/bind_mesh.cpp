#include "bind.h"

namespace gamer::bindings {
void bind_mesh(pybind11::module_& /*m*/) {}
}  // namespace gamer::bindings

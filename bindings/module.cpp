#include "bind.h"
#include "gamer/version.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "GAMer core (C++). Import pygamer, not this module.";
  m.attr("__version__") = gamer::version();
  using namespace gamer::bindings;
  bind_errors(m);
  bind_mesh(m);
  bind_io(m);
  bind_conditioning(m);
  bind_repair(m);
  bind_analysis(m);
  bind_tetrahedralize(m);
  bind_molecule(m);
}

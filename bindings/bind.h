#pragma once
// One bind_<area>() per core area; module.cpp calls them in dependency order.
#include <pybind11/pybind11.h>

namespace gamer::bindings {
void bind_errors(pybind11::module_& m);
void bind_mesh(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_conditioning(pybind11::module_& m);
void bind_coarsening(pybind11::module_& m);  // bind_conditioning_coarsen.cpp, called by bind_conditioning
void bind_repair(pybind11::module_& m);
void bind_analysis(pybind11::module_& m);
void bind_tetrahedralize(pybind11::module_& m);
void bind_molecule(pybind11::module_& m);
}  // namespace gamer::bindings

#pragma once
// Long core calls run with the GIL released, so other Python threads (the Blender add-on's UI,
// a progress bar) keep running. Shared by the bindings whose core calls touch no Python object.
#include <pybind11/pybind11.h>

#include <utility>

namespace gamer::bindings {

// Returns call() computed with the GIL released; the GIL is held again when this returns, so the
// caller converts the result to Python objects.
template <class Call>
auto without_gil(Call&& call) {
  pybind11::gil_scoped_release release;
  return std::forward<Call>(call)();
}

}  // namespace gamer::bindings

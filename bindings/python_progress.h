#pragma once
// A Python progress callable as a core ProgressCallback, shared by the conditioning bindings
// (smoothing, coarsening, hole filling). The core calls it while the GIL is released, so the call
// takes the GIL; and since the core may copy the callback with its options (coarsen_dense copies
// into CoarsenOptions) the copies share one reference to the callable: copying or destroying
// them never touches a Python reference count without the GIL, the last one takes it.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "gamer/types.h"

namespace gamer::bindings {

using ProgressArg = std::optional<pybind11::function>;

// progress(fraction, message) -> None or a true value continues, a false one cancels.
inline ProgressCallback python_progress(const ProgressArg& f) {
  if (!f) return {};
  std::shared_ptr<pybind11::function> fn(new pybind11::function(*f), [](pybind11::function* p) {
    pybind11::gil_scoped_acquire gil;
    delete p;
  });
  return [fn](double fraction, const std::string& message) {
    pybind11::gil_scoped_acquire gil;
    pybind11::object r = (*fn)(fraction, message);
    return r.is_none() || r.cast<bool>();
  };
}

}  // namespace gamer::bindings

#include <pybind11/pybind11.h>

#include "bind.h"
#include "gamer/error.h"

namespace py = pybind11;

namespace gamer::bindings {
// Core exceptions become Python exceptions: MeshError (base), FileError(MeshError, OSError) and
// Cancelled. Anything else std:: becomes RuntimeError through pybind11's default translation.
void bind_errors(py::module_& m) {
  static py::exception<MeshError> mesh_error(m, "MeshError", PyExc_RuntimeError);
  mesh_error.attr("__doc__") =
      "A mesh or an option an operation cannot handle; the message says what and where (which domain, "
      "face, vertex or option). A RuntimeError; FileError and the TetGen failures are MeshErrors too.";
  static py::handle file_error_type = [&m] {
    py::object bases = py::make_tuple(mesh_error, py::handle(PyExc_OSError));
    py::object type = py::reinterpret_steal<py::object>(
        PyErr_NewExceptionWithDoc("pygamer._core.FileError",
                                  "A file that cannot be read or written: \"<file>:<line>: what\" (line 0 when "
                                  "no text line is at fault; then the message gives the byte offset). Both a "
                                  "MeshError and an OSError.",
                                  bases.ptr(), nullptr));
    m.attr("FileError") = type;
    return type.release();
  }();
  static py::exception<Cancelled> cancelled(m, "Cancelled", PyExc_RuntimeError);
  cancelled.attr("__doc__") =
      "A progress callback returned False; the operation stopped and left its input unchanged.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileError& e) {
      PyErr_SetString(file_error_type.ptr(), e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(mesh_error.ptr(), e.what());
    }
  });
}
}  // namespace gamer::bindings

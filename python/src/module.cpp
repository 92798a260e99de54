// The module arbiter._arbiter: the C++ half of the Python package `arbiter` (python/arbiter).

#include "arbiter/geometry/errors.hpp"
#include "arbiter/verification/format.hpp"
#include "common.hpp"

namespace py = pybind11;

namespace arbiter::python {

namespace {
// Created once at import and kept for the interpreter's life (never released: module state).
PyObject* gFormatError = nullptr;
PyObject* gMapLoadError = nullptr;
}  // namespace

py::object formatErrorType() { return py::reinterpret_borrow<py::object>(gFormatError); }
py::object mapLoadErrorType() { return py::reinterpret_borrow<py::object>(gMapLoadError); }

}  // namespace arbiter::python

PYBIND11_MODULE(_arbiter, m) {
  namespace ap = arbiter::python;
  m.doc() = "The C++ half of the arbiter package; import `arbiter`, not this module.";
  ap::gFormatError = PyErr_NewExceptionWithDoc("arbiter.FormatError",
                                               "A malformed graph or replay file; the message names the file, the place "
                                               "inside it and what is wrong (the CLI's exit-2 message).",
                                               PyExc_ValueError, nullptr);
  ap::gMapLoadError = PyErr_NewExceptionWithDoc("arbiter.MapLoadError",
                                                "A map file that cannot be loaded; the message names the file, the element "
                                                "and what is wrong, `issues` lists every problem.",
                                                PyExc_ValueError, nullptr);
  m.attr("FormatError") = ap::formatErrorType();
  m.attr("MapLoadError") = ap::mapLoadErrorType();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const arbiter::verification::FormatError& e) {
      PyErr_SetString(ap::gFormatError, e.what());
    } catch (const arbiter::geometry::MapLoadError& e) {
      PyErr_SetString(ap::gMapLoadError, e.what());
    }
  });
  ap::bindKernel(m);
  ap::bindCheckers(m);
  ap::bindMaps(m);
  ap::bindDriving(m);
  ap::bindDrive(m);
}

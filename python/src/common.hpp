#pragma once
// Shared by the translation units of the Python module: the kernel instantiated on Python
// objects (any Python object is an environment or a command), and the conversion of Python
// exceptions into the C++ exceptions the kernel records (S3).
//
// The GIL: every entry point of the module is called from Python with the GIL held, and the
// module never releases it, so every call into Python (behaviors, cost estimators, verifiers)
// and every py::object copy or release made by the kernel happens under the GIL.

#include <pybind11/pybind11.h>

#include <optional>
#include <stdexcept>
#include <string>

#include "arbiter/arbitration/arbitration.hpp"

namespace arbiter::python {

namespace py = pybind11;
namespace arb = arbiter::arbitration;

using Env = py::object;
using Cmd = py::object;
using PyNode = arb::Node<Env, Cmd>;
using PyGraph = arb::Graph<Env, Cmd>;

/// A Python exception raised inside a call from the kernel, as the C++ exception the kernel
/// catches and records: its text is str(exception), or the exception's type name when that is
/// empty, exactly what a C++ behavior's std::exception::what() gives.
class PythonError : public std::runtime_error {
 public:
  explicit PythonError(const py::error_already_set& e);
  static std::string textOf(const py::error_already_set& e);
};

/// Calls `fn(args...)`, turning a Python exception into PythonError.
template <typename... Args>
py::object callPython(const py::handle& fn, Args&&... args) {
  try {
    return fn(std::forward<Args>(args)...);
  } catch (py::error_already_set& e) {
    throw PythonError(e);
  }
}

/// The structure of a graph given from Python: a Graph, a node (its root), a Structure, or the
/// path of a graph file (str or os.PathLike). Raises arbiter.FormatError for a bad file.
arb::GraphStructure structureOf(const py::handle& graph);

/// The structure of a Graph or a node built in Python; nullopt for anything else.
std::optional<arb::GraphStructure> structureOfLiveGraph(const py::handle& h);

/// The structure of a DrivingStack or DrivingGraph; nullopt for anything else.
std::optional<arb::GraphStructure> structureOfDrivingGraph(const py::handle& h);

/// The Python exception types of the module (set in module.cpp).
py::object formatErrorType();

void bindKernel(py::module_& m);
void bindCheckers(py::module_& m);
void bindMaps(py::module_& m);
void bindDriving(py::module_& m);
void bindDrive(py::module_& m);

}  // namespace arbiter::python

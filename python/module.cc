// The Python module graspscore._graspscore (python/README.md): objects, grippers, the proposer,
// the analysis (arrays in, arrays out), the rollouts (threads, the GIL released), the probe,
// the calibration and the report, each a thin layer over the library function the command
// line uses. InputError becomes graspscore.InputError, a ValueError, with the same message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "analyzer/error.h"
#include "python/convert.h"

namespace py = pybind11;

namespace graspscore::python {
void AddObjects(py::module_& m);
void AddAnalysis(py::module_& m);
void AddSimulation(py::module_& m);
}  // namespace graspscore::python

PYBIND11_MODULE(_graspscore, m) {
  m.doc() = "graspscore: grasp stability analysis for parallel grippers, checked in MuJoCo (C++ core).";
  static py::exception<graspscore::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graspscore::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  graspscore::python::AddObjects(m);
  graspscore::python::AddAnalysis(m);
  graspscore::python::AddSimulation(m);
}

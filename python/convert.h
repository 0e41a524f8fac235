// Conversions between the library's types and Python: JSON documents as dicts, poses as
// (N, 4, 4) float64 arrays, vectors as arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analyzer/grasp.h"
#include "analyzer/pose.h"

namespace graspscore::python {

namespace py = pybind11;

// A JSON document as Python objects (dict, list, float, ...), through the json module.
py::object ToPython(const nlohmann::json& j);

// A Python object that json.dumps accepts, as JSON.
nlohmann::json FromPython(const py::handle& o);

// An (N, 4, 4) float64 array of poses (each checked: finite, orthonormal rotation, last row
// 0 0 0 1); InputError naming `what` and the index otherwise.
std::vector<Pose> PosesFromArray(const py::array& poses, const std::string& what);

// Poses as an (N, 4, 4) float64 array.
py::array_t<double> PosesToArray(const std::vector<Pose>& poses);

// One Eigen vector per row as an (N, 3) float64 array.
py::array_t<double> RowsToArray(const std::vector<Eigen::Vector3d>& rows);

// Grasps from poses in the object frame, widths (N, or empty: 0) and ids (N, or empty:
// g0001, ...).
std::vector<Grasp> GraspsFrom(const py::array& poses_OG, const std::vector<double>& widths,
                              const std::vector<std::string>& ids);

}  // namespace graspscore::python

// Conversions between the library's types and Python: JSON documents as dicts, poses as
// (N, 4, 4) float64 arrays, vectors as arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/grasp.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/pose.h"

namespace graspscore::python {

namespace py = pybind11;

// A JSON document as Python objects (dict, list, float, ...), through the json module.
py::object ToPython(const nlohmann::json& j);

// A Python object that json.dumps accepts, as JSON; InputError naming `what` for NaN, ±inf and
// what is not JSON.
nlohmann::json FromPython(const py::handle& o, const std::string& what);

// An (N, 4, 4) array of poses (anything NumPy makes a float64 array of: an array, nested lists),
// each checked: finite, orthonormal rotation, last row 0 0 0 1; InputError naming `what` and the
// index otherwise.
std::vector<Pose> PosesFromArray(const py::object& poses, const std::string& what);

// Poses as an (N, 4, 4) float64 array.
py::array_t<double> PosesToArray(const std::vector<Pose>& poses);

// One Eigen vector per row as an (N, 3) float64 array.
py::array_t<double> RowsToArray(const std::vector<Eigen::Vector3d>& rows);

// Grasps from poses in the object frame, widths (N, or empty: 0) and ids (N, or empty:
// g0001, ...), checked as a grasp file's are (CheckGraspWidth against the gripper,
// CheckGraspTranslation, FirstRepeatedId): InputError naming the argument and the index.
std::vector<Grasp> GraspsFrom(const py::object& poses_OG, const std::vector<double>& widths,
                              const std::vector<std::string>& ids, const GripperSpec& gripper);

// A seed argument: a Python int in [0, 2^63 − 1] (ParseSeed), else InputError naming `what`.
std::uint64_t SeedFrom(const py::handle& seed, const std::string& what);

// InputError naming slide_directions when it is outside ranges::kSlideDirections.
void CheckSlideDirections(int slide_directions);

// Records the files the object and the gripper (when given) were loaded from as inputs of the
// running call (analyzer/command_files.h): none of its outputs may overwrite them.
void RecordInputs(const ObjectModel& object, const std::optional<GripperSpec>& gripper);

}  // namespace graspscore::python

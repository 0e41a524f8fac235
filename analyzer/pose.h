// Rigid poses X_AB (frame B expressed in frame A) and their checked conversion from files.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace graspscore {

using Pose = Eigen::Isometry3d;

// Tolerance on ||RᵀR − I|| (max abs entry) and |det R − 1| accepted from files.
inline constexpr double kOrthonormalTolerance = 1e-6;

// Checks a 4×4 matrix is a rigid pose: finite, rotation orthonormal within
// kOrthonormalTolerance with det +1, last row 0 0 0 1. Throws InputError naming where/field.
Pose CheckedPose(const Eigen::Matrix4d& m, const std::string& where, const std::string& field);

// Reads a 4×4 row-major nested JSON array as a checked pose.
Pose PoseFromJson(const nlohmann::json& j, const std::string& where, const std::string& field);

// Writes a pose as a 4×4 row-major nested JSON array.
nlohmann::json PoseToJson(const Pose& X);

// Vector3 from a JSON array of 3 finite numbers; throws InputError otherwise.
Eigen::Vector3d Vec3FromJson(const nlohmann::json& j, const std::string& where,
                             const std::string& field);

// Vector3 as a JSON array.
nlohmann::json Vec3ToJson(const Eigen::Vector3d& v);

// Rotation angle [rad] of R_ABᵀ R_AC, in [0, π].
double RotationAngle(const Eigen::Matrix3d& R_AB, const Eigen::Matrix3d& R_AC);

}  // namespace graspscore

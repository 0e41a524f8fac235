#include "analyzer/pose.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analyzer/error.h"
#include "analyzer/json_util.h"

namespace graspscore {

Pose CheckedPose(const Eigen::Matrix4d& m, const std::string& where, const std::string& field) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m(r, c)))
        ThrowInput(where, field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
                   "must be finite, got " + FormatNumber(m(r, c)));
  const Eigen::RowVector4d last = m.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kOrthonormalTolerance) {
    std::ostringstream s;
    s << "last row must be 0 0 0 1, got " << last;
    ThrowInput(where, field, s.str());
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > kOrthonormalTolerance)
    ThrowInput(where, field,
               "rotation is not orthonormal (max |RᵀR − I| = " + FormatNumber(err) + ", tolerance 1e-6)");
  const double det = R.determinant();
  if (std::abs(det - 1.0) > kOrthonormalTolerance)
    ThrowInput(where, field, "rotation must have determinant +1, got " + FormatNumber(det));
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

Pose PoseFromJson(const nlohmann::json& j, const std::string& where, const std::string& field) {
  if (!j.is_array() || j.size() != 4)
    ThrowInput(where, field, "expected a 4×4 row-major nested array, got " + j.dump());
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const auto& row = j[static_cast<size_t>(r)];
    const std::string row_field = field + "[" + std::to_string(r) + "]";
    if (!row.is_array() || row.size() != 4)
      ThrowInput(where, row_field, "expected 4 numbers, got " + row.dump());
    for (int c = 0; c < 4; ++c)
      m(r, c) = NumberValue(row[static_cast<size_t>(c)], where, row_field + "[" + std::to_string(c) + "]");
  }
  return CheckedPose(m, where, field);
}

nlohmann::json PoseToJson(const Pose& X) {
  const Eigen::Matrix4d m = X.matrix();
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) j.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return j;
}

Eigen::Vector3d Vec3FromJson(const nlohmann::json& j, const std::string& where,
                             const std::string& field) {
  if (!j.is_array() || j.size() != 3)
    ThrowInput(where, field, "expected an array of 3 numbers, got " + j.dump());
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = NumberValue(j[static_cast<size_t>(i)], where, field + "[" + std::to_string(i) + "]");
  return v;
}

nlohmann::json Vec3ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double RotationAngle(const Eigen::Matrix3d& R_AB, const Eigen::Matrix3d& R_AC) {
  const Eigen::Matrix3d R_BC = R_AB.transpose() * R_AC;
  const double c = std::clamp((R_BC.trace() - 1.0) / 2.0, -1.0, 1.0);
  // acos loses precision near 0; use the skew part for small angles.
  const Eigen::Vector3d w(R_BC(2, 1) - R_BC(1, 2), R_BC(0, 2) - R_BC(2, 0),
                          R_BC(1, 0) - R_BC(0, 1));
  return std::atan2(0.5 * w.norm(), c);
}

}  // namespace graspscore

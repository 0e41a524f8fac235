// Helpers shared by the analyzer tests.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "analyzer/error.h"
#include "analyzer/feasibility.h"
#include "analyzer/pose.h"

namespace graspscore::testing {

// The message of the InputError `f` throws ("" if none).
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A fresh, empty temporary directory for one test.
inline std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspscore_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes text to a file and returns its path as a string.
inline std::string WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

// A pose from a rotation (axis-angle) and a translation.
inline Pose MakePose(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// A uniformly random rigid pose (seeded).
inline Pose RandomPose(std::mt19937_64& rng, double extent_m) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-extent_m, extent_m);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// An axis-aligned box of clutter with its centre and half extents in W [m].
inline Obstacle ObstacleBox(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  Obstacle o;
  o.name = name;
  o.box_W.X_AB.translation() = centre;
  o.box_W.half_extents_m = half;
  return o;
}

}  // namespace graspscore::testing

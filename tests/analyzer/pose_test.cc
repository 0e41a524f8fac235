#include "analyzer/pose.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "analyzer/error.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

TEST(RotationAngle, RecoversAxisAngleAcrossTheRange) {
  std::mt19937_64 rng(1);
  for (double angle : {0.0, 1e-7, 0.01, 1.0, 2.5, std::numbers::pi - 1e-6}) {
    const Pose A = testing::RandomPose(rng, 1.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    EXPECT_NEAR(RotationAngle(A.linear(), A.linear() * R), angle, 1e-9);
  }
}

TEST(PoseJson, RoundTripsExactly) {
  std::mt19937_64 rng(8);
  const Pose X = testing::RandomPose(rng, 1.0);
  const Pose Y = PoseFromJson(PoseToJson(X), "mem", "X");
  EXPECT_EQ(X.matrix(), Y.matrix());
}

TEST(CheckedPose, AcceptsSmallRoundingAndRejectsLargerErrors) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 1) = 1e-8;
  EXPECT_NO_THROW(CheckedPose(m, "f", "X"));
  m(0, 1) = 1e-4;
  EXPECT_THROW(CheckedPose(m, "f", "X"), InputError);
}

TEST(Vec3FromJson, NamesTheBadElement) {
  try {
    Vec3FromJson(nlohmann::json::parse(R"([1, "a", 3])"), "file.json", "com");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file.json: com[1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspscore

#include "analyzer/torque.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

using testing::MakePose;
using testing::RandomPose;
constexpr double kPi = std::numbers::pi;

// A top-down grasp: approach −z_W, closing along +y_W, so z_G = x_G × y_G = +x_W.
Pose TopDownGrasp(const Eigen::Vector3d& p_WG) {
  Pose X = Pose::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  X.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  X.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  X.translation() = p_WG;
  return X;
}

TEST(LiftTorque, LevelGraspCoMAheadAlongApproachTwistsAboutClosingAxis) {
  // G aligned with W: approach +x_W, closing +y_W. 1 kg, CoM 0.1 m ahead along x_W.
  // τ_W = (0.1, 0, 0) × (0, 0, −9.81) = (0, +0.981, 0): about +y_G.
  const Pose X_WG = Pose::Identity();
  const Eigen::Vector3d tau = LiftTorque_G(X_WG, Eigen::Vector3d(0.1, 0, 0), 1.0);
  EXPECT_NEAR(tau.x(), 0.0, 1e-12);
  EXPECT_NEAR(tau.y(), 0.981, 1e-12);
  EXPECT_NEAR(tau.z(), 0.0, 1e-12);
}

TEST(LiftTorque, TopDownGraspCoMAlongClosingAxisTwistsAboutZ) {
  // CoM 0.1 m along +y_W (the closing axis): τ_W = (0.1 ŷ) × (−9.81 ẑ) = −0.981 x̂_W = −0.981 z_G.
  const Pose X_WG = TopDownGrasp(Eigen::Vector3d(0.2, 0.3, 0.05));
  const Eigen::Vector3d tau =
      LiftTorque_G(X_WG, Eigen::Vector3d(0.2, 0.4, 0.05), 1.0);
  EXPECT_NEAR(tau.x(), 0.0, 1e-12);
  EXPECT_NEAR(tau.y(), 0.0, 1e-12);
  EXPECT_NEAR(tau.z(), -0.981, 1e-12);
}

TEST(LiftTorque, TopDownGraspCoMAlongWorldXTwistsAboutClosingAxis) {
  const Pose X_WG = TopDownGrasp(Eigen::Vector3d(0, 0, 0.05));
  const Eigen::Vector3d tau = LiftTorque_G(X_WG, Eigen::Vector3d(0.1, 0, 0.02), 1.0);
  EXPECT_NEAR(tau.x(), 0.0, 1e-12);
  EXPECT_NEAR(tau.y(), 0.981, 1e-12);
  EXPECT_NEAR(tau.z(), 0.0, 1e-12);
}

TEST(LiftTorque, ZeroWhenGraspCentreIsAtCoM) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100; ++i) {
    const Pose X_WG = RandomPose(rng, 0.5);
    EXPECT_LT(LiftTorque_G(X_WG, X_WG.translation(), 2.3).norm(), 1e-12);
  }
}

TEST(LiftTorque, VerticalOffsetGivesNoTorque) {
  // A CoM straight below the grasp centre hangs in equilibrium.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Pose X_WG = RandomPose(rng, 0.5);
    const Eigen::Vector3d p_WC = X_WG.translation() - Eigen::Vector3d(0, 0, 0.3);
    EXPECT_LT(LiftTorque_G(X_WG, p_WC, 1.0).norm(), 1e-12);
  }
}

TEST(SlideTorque, FrictionAtProjectedCoMOpposesMotion) {
  // G aligned with W at height 0.05 above the CoM's footprint; sliding along +x_W the
  // table drags the object back (−x) at z = 0, 0.05 m below the grasp centre:
  // τ = (0, 0, −0.05) × (−μ m g, 0, 0) = (0, +0.05 μ m g, 0).
  const Pose X_WG = MakePose(Eigen::Vector3d::UnitZ(), 0.0, Eigen::Vector3d(0, 0, 0.05));
  const double mu = 0.4, m = 2.0;
  const Eigen::Vector3d tau = SlideTorque_G(X_WG, Eigen::Vector3d(0, 0, 0.02), m, mu, 0.0);
  EXPECT_NEAR(tau.x(), 0.0, 1e-12);
  EXPECT_NEAR(tau.y(), 0.05 * mu * m * kGravity, 1e-12);
  EXPECT_NEAR(tau.z(), 0.0, 1e-12);
}

TEST(SlideTorque, ScalesLinearlyWithTableFriction) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 50; ++i) {
    const Pose X_WG = RandomPose(rng, 0.3);
    const Eigen::Vector3d p_WC(0.05, -0.02, 0.03);
    const double theta = 0.37 * i;
    const Eigen::Vector3d t1 = SlideTorque_G(X_WG, p_WC, 0.5, 0.2, theta);
    const Eigen::Vector3d t3 = SlideTorque_G(X_WG, p_WC, 0.5, 0.6, theta);
    EXPECT_LT((t3 - 3.0 * t1).norm(), 1e-12);
  }
}

TEST(TorqueMargin, IsWorstAxisRatio) {
  EXPECT_DOUBLE_EQ(TorqueMargin(Eigen::Vector3d(0.1, -0.3, 0.2), Eigen::Vector3d(1, 0.5, 0.1)), 2.0);
  EXPECT_DOUBLE_EQ(TorqueMargin(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1)), 0.0);
}

TEST(SlideDirections, AreEvenlySpacedFromZero) {
  const auto th = SlideDirections(8);
  ASSERT_EQ(th.size(), 8u);
  for (size_t k = 0; k < th.size(); ++k) EXPECT_NEAR(th[k], kPi / 4 * static_cast<double>(k), 1e-15);
}

TorqueScene SomeScene(const Pose& X_WO) {
  TorqueScene s;
  s.X_WO = X_WO;
  s.p_OC = Eigen::Vector3d(0.08, 0.01, 0.015);
  s.mass_kg = 0.7;
  s.table_friction = 0.5;
  s.tau_max_Nm = Eigen::Vector3d(0.3, 0.08, 0.6);
  s.slide_directions = 16;
  return s;
}

TEST(AnalyzeSlide, WorstDirectionMatchesDirectEvaluation) {
  std::mt19937_64 rng(5);
  const TorqueScene scene = SomeScene(MakePose(Eigen::Vector3d::UnitZ(), 0.4, {0.1, 0.2, 0.0}));
  for (int i = 0; i < 100; ++i) {
    const Pose X_OG = RandomPose(rng, 0.1);
    std::vector<Eigen::Vector3d> per;
    const SlideResult r = AnalyzeSlide(scene, X_OG, &per);
    ASSERT_EQ(per.size(), 16u);
    double worst = 0;
    const Pose X_WG = scene.X_WO * X_OG;
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector3d direct = SlideTorque_G(X_WG, scene.X_WO * scene.p_OC, scene.mass_kg,
                                                   scene.table_friction, 2 * kPi * k / 16);
      EXPECT_LT((direct - per[static_cast<size_t>(k)]).norm(), 1e-12);
      worst = std::max(worst, TorqueMargin(direct, scene.tau_max_Nm));
    }
    EXPECT_NEAR(r.margin, worst, 1e-12);
    EXPECT_EQ(r.stable, worst <= 1.0);
  }
}

TEST(AnalyzeProperties, InvariantUnderRotatingTheSceneAboutWorldZ) {
  // Rotating object and grasps together about z_W keeps lift torques in G; for rotations
  // by a multiple of 2π/K the sampled slide directions map onto each other too.
  std::mt19937_64 rng(9);
  const TorqueScene a = SomeScene(MakePose(Eigen::Vector3d::UnitZ(), 0.0, {0, 0, 0}));
  for (int step : {1, 3, 8, 13}) {
    const double alpha = 2 * kPi * step / 16;
    TorqueScene b = a;
    b.X_WO = MakePose(Eigen::Vector3d::UnitZ(), alpha, {0.3, -0.7, 0.0}) * a.X_WO;
    for (int i = 0; i < 50; ++i) {
      const Pose X_OG = RandomPose(rng, 0.1);
      const LiftResult la = AnalyzeLift(a, X_OG), lb = AnalyzeLift(b, X_OG);
      EXPECT_LT((la.tau_G - lb.tau_G).norm(), 1e-12);
      EXPECT_EQ(la.stable, lb.stable);
      const SlideResult sa = AnalyzeSlide(a, X_OG), sb = AnalyzeSlide(b, X_OG);
      EXPECT_NEAR(sa.margin, sb.margin, 1e-12);
      EXPECT_EQ(sa.stable, sb.stable);
    }
  }
}

TEST(AnalyzeProperties, FlippingTheFingersKeepsTheLiftClass) {
  // Rotating G by π about its approach axis swaps the fingers: τ_y and τ_z change sign only.
  std::mt19937_64 rng(13);
  const TorqueScene scene = SomeScene(Pose::Identity());
  const Pose flip = MakePose(Eigen::Vector3d::UnitX(), kPi, Eigen::Vector3d::Zero());
  int stable = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose X_OG = RandomPose(rng, 0.15);
    const LiftResult a = AnalyzeLift(scene, X_OG), b = AnalyzeLift(scene, X_OG * flip);
    EXPECT_NEAR(a.tau_G.x(), b.tau_G.x(), 1e-12);
    EXPECT_NEAR(a.tau_G.y(), -b.tau_G.y(), 1e-12);
    EXPECT_NEAR(a.tau_G.z(), -b.tau_G.z(), 1e-12);
    EXPECT_EQ(a.stable, b.stable);
    EXPECT_NEAR(a.margin, b.margin, 1e-12);
    stable += a.stable;
  }
  // The sample contains both classes, so the property is exercised for each.
  EXPECT_GT(stable, 0);
  EXPECT_LT(stable, 200);
}

}  // namespace
}  // namespace graspscore

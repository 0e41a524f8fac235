#include "renders/observe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analyzer/error.h"
#include "tests/mjcf/sim_test_util.h"

namespace graspscore {
namespace {

// Distance of p (in W) from the surface of a box of half extents h at X_WO (0 on its faces).
double OffSurface(const Pose& X_WO, const Eigen::Vector3d& h, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d q = (X_WO.inverse() * p_W).cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  return outside > 0 ? outside : -q.maxCoeff();
}

class ObserveTest : public testing::MujocoTest {};

// A box at rest seen by robot-like cameras: every point lies on the box's surface (none on the
// table or the parked hand), every camera sees it from its stated height and distance, and
// the same seed gives the same cloud.
TEST_F(ObserveTest, APartialCloudOfABoxLiesOnItsSurfaceFromCamerasInTheirRanges) {
  const Eigen::Vector3d half(0.03, 0.02, 0.05);
  const Scene scene = BuildScene(testing::BoxObject(half, 0.2, 0.8), DefaultGripperSpec(), SceneOptions{});
  ObserveOptions o;
  o.views = 3;
  const Observation a = Observe(scene, o);
  ASSERT_EQ(a.views.size(), 3u);
  ASSERT_EQ(a.points_W.size(), a.view_of_point.size());
  double worst = 0;
  for (const Eigen::Vector3d& p : a.points_W) worst = std::max(worst, std::abs(OffSurface(scene.X_WO_settled, half, p)));
  EXPECT_LT(worst, 0.001);
  for (const ObservedView& v : a.views) {
    EXPECT_GT(v.points, 300);
    const Eigen::Vector3d eye = v.X_WC.translation();
    EXPECT_GE(eye.z(), o.height_min_m - 1e-9);
    EXPECT_LE(eye.z(), o.height_max_m + 1e-9);
    const double horizontal = (eye - scene.X_WO_settled.translation()).head<2>().norm();
    EXPECT_GE(horizontal, o.distance_min_m - 1e-9);
    EXPECT_LE(horizontal, o.distance_max_m + 1e-9);
  }
  const Observation b = Observe(scene, o);
  EXPECT_EQ(a.points_W, b.points_W);
  o.seed = 2;
  EXPECT_NE(Observe(scene, o).points_W, a.points_W);
}

// Depth noise of σ = noise · z² spreads the points off the surface by about that much.
TEST_F(ObserveTest, DepthNoiseSpreadsThePointsAsStated) {
  const Eigen::Vector3d half(0.03, 0.02, 0.05);
  const Scene scene = BuildScene(testing::BoxObject(half, 0.2, 0.8), DefaultGripperSpec(), SceneOptions{});
  ObserveOptions o;
  o.views = 1;
  o.noise_m = 0.004;
  const Observation a = Observe(scene, o);
  double sum2 = 0, z2 = 0;
  for (const Eigen::Vector3d& p : a.points_W) {
    const double d = OffSurface(scene.X_WO_settled, half, p);
    sum2 += d * d;
    const double z = (p - a.views[0].X_WC.translation()).dot(a.views[0].X_WC.linear().col(2));
    z2 += std::pow(o.noise_m * z * z, 2);
  }
  // Off the surface along the ray: the distance is at most the depth error, and a good share of it.
  const double n = static_cast<double>(a.points_W.size());
  const double rms = std::sqrt(sum2 / n), expected = std::sqrt(z2 / n);
  EXPECT_LT(rms, 1.1 * expected);
  EXPECT_GT(rms, 0.3 * expected);
  o.views = 0;
  EXPECT_THROW(Observe(scene, o), InputError);
}

}  // namespace
}  // namespace graspscore

#include "analyzer/feasibility.h"

#include <gtest/gtest.h>

#include "analyzer/mass_properties.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

// A 6 × 4 × 6 cm box resting on the table, O at its centre.
ObjectModel SmallBox() {
  ObjectModel o;
  o.name = "box";
  Part p;
  p.shape = Shape::kBox;
  p.size_m = {0.03, 0.02, 0.03};
  p.mass_kg = 0.2;
  o.parts.push_back(p);
  ComputeMassProperties(o, 0.2);
  o.X_WO = DefaultRestingPose(o);
  return o;
}

// From above, closing across the box's 4 cm (along y), 2 mm above its centre (the fingertips,
// 31 mm ahead of G, then clear the table).
Pose TopDown() {
  Pose X = Pose::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  X.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  X.linear().col(2) = X.linear().col(0).cross(X.linear().col(1));
  X.translation() = Eigen::Vector3d(0, 0, 0.002);
  return X;
}

using testing::ObstacleBox;

TEST(Feasibility, AnObstacleWhereAFingerGoesBlocksTheGraspAndIsNamed) {
  const ObjectModel box = SmallBox();
  const auto bounds = PartBounds(box);
  const GripperSpec g = DefaultGripperSpec();
  const ApproachParams p;
  ASSERT_TRUE(CheckApproach(box, bounds, g, TopDown(), 0.04, p).feasible);
  // Beside the box where the +y finger comes down (the box's face at y = 0.02).
  const Obstacle wall = ObstacleBox("wall", {0, 0.045, 0.05}, {0.05, 0.01, 0.05});
  const Feasibility f = CheckApproach(box, bounds, g, TopDown(), 0.04, p, {wall});
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.collision, Collision::kGripperObstacle);
  EXPECT_EQ(f.Reason(), "gripper_hits_obstacle");
  EXPECT_NE(f.detail.find("wall"), std::string::npos) << f.detail;
  // Far along x it is out of the way; grown by a margin that reaches the finger it blocks.
  const Obstacle far = ObstacleBox("far", {0.3, 0.045, 0.05}, {0.05, 0.01, 0.05});
  EXPECT_TRUE(CheckApproach(box, bounds, g, TopDown(), 0.04, p, {far}).feasible);
  EXPECT_FALSE(CheckApproach(box, bounds, g, TopDown(), 0.04, p, {far}, 0.5).feasible);
}

TEST(Feasibility, AnObjectMeetsAnObstacleWithinTheMargin) {
  const ObjectModel box = SmallBox();  // its +y face at y = 0.02
  const Obstacle beside = ObstacleBox("beside", {0, 0.04, 0.05}, {0.05, 0.01, 0.05});  // its face at y = 0.03
  EXPECT_FALSE(ObjectMeetsObstacle(box, box.X_WO, {beside}, 0.005));
  EXPECT_TRUE(ObjectMeetsObstacle(box, box.X_WO, {beside}, 0.011));
  Pose moved = box.X_WO;
  moved.translation().y() += 0.015;
  EXPECT_TRUE(ObjectMeetsObstacle(box, moved, {beside}, 0.0));
}

TEST(Feasibility, GripperMeetsTheFirstObstacleItEnters) {
  const GripperSpec g = DefaultGripperSpec();
  Pose X_WG = TopDown();
  X_WG.translation() = Eigen::Vector3d(0, 0, 0.05);
  // The palm is behind G (above it, for a grasp from above); G itself lies between the fingers.
  const std::vector<Obstacle> boxes = {ObstacleBox("far", {1, 1, 0.05}, {0.01, 0.01, 0.01}),
                                       ObstacleBox("palm", {0, 0, 0.15}, {0.02, 0.02, 0.05})};
  EXPECT_EQ(GripperMeetsObstacle(g, X_WG, 0.04, {ObstacleBox("between", {0, 0, 0.05}, {0.005, 0.005, 0.005})}, 1e-4, 0), -1);
  EXPECT_EQ(GripperMeetsObstacle(g, X_WG, 0.04, boxes, 1e-4, 0), 1);
  EXPECT_EQ(GripperMeetsObstacle(g, X_WG, 0.04, {boxes[0]}, 1e-4, 0), -1);
}

}  // namespace
}  // namespace graspscore

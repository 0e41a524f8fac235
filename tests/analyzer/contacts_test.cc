#include "analyzer/contacts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analyzer/analysis.h"
#include "analyzer/geometry.h"
#include "analyzer/gripper.h"
#include "analyzer/mass_properties.h"
#include "analyzer/torque.h"

namespace graspscore {
namespace {

constexpr double kPi = std::numbers::pi;

ObjectModel OnePart(const std::string& name, Shape shape, const Eigen::Vector3d& size, double mass_kg) {
  ObjectModel o;
  o.name = name;
  Part p;
  p.name = name;
  p.shape = shape;
  p.size_m = size;
  p.mass_kg = mass_kg;
  o.parts.push_back(p);
  ComputeMassProperties(o, mass_kg);
  o.X_WO = DefaultRestingPose(o);
  return o;
}

// A side grasp: approach +x_O, closing +y_O, at height z in O.
Pose SideGrasp(double x, double z) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(x, 0, z);
  return X;
}

TEST(FindContacts, BoxFacesUnderBothPadsAtTheirWidth) {
  const ObjectModel box = OnePart("box", Shape::kBox, {0.02, 0.03, 0.05}, 0.2);
  const GraspContacts c = FindContacts(box, DefaultGripperSpec(), SideGrasp(0, 0.01), 0.08);
  ASSERT_TRUE(c.found) << c.why_not;
  EXPECT_NEAR(c.plus_G.y(), 0.03, 1e-9);
  EXPECT_NEAR(c.minus_G.y(), -0.03, 1e-9);
  EXPECT_NEAR(c.separation_m, 0.06, 1e-9);
  // The pads overlap the 4 cm face over x ∈ [−0.02, 0.02]: the contact is its centre, to the
  // ray spacing (5 mm).
  EXPECT_NEAR(c.pivot_G.x(), 0.0, 0.003);
  EXPECT_NEAR(c.pivot_G.z(), 0.0, 1e-9);
}

TEST(FindContacts, ReportsAPadThatMeetsNothing) {
  const ObjectModel box = OnePart("box", Shape::kBox, {0.02, 0.03, 0.05}, 0.2);
  // 10 cm beyond the box along the approach: the pads close on air.
  const GraspContacts c = FindContacts(box, DefaultGripperSpec(), SideGrasp(0.12, 0.0), 0.08);
  EXPECT_FALSE(c.found);
  EXPECT_NE(c.why_not.find("neither"), std::string::npos);
  EXPECT_EQ(c.pivot_G, Eigen::Vector3d::Zero());
}

TEST(FindContacts, GraspBackedOffAlongApproachHoldsTheSameContactsAndLoads) {
  // A can standing on the table, grasped from the side at its axis: the pads touch the two
  // lines of the can nearest them. Backing the gripper off 20 mm along −x leaves those lines
  // on the pads (now nearer the fingertips): the pivot moves to x_G = +20 mm and the loads
  // about it are those of the centred grasp.
  const ObjectModel can = OnePart("can", Shape::kCylinder, {0.033, 0.06, 0}, 0.35);
  const GripperSpec gripper = DefaultGripperSpec();
  Grasp centred{"centred", SideGrasp(0.0, 0.02), 0.075, 1.0, std::nullopt};
  Grasp backed{"backed", SideGrasp(-0.02, 0.02), 0.075, 1.0, std::nullopt};
  AnalysisOptions options;
  options.model = TorqueModel::kThesis;
  const Analysis a = AnalyzeGrasps(can, gripper, {centred, backed}, options);
  const GraspAnalysis& c = a.grasps[0];
  const GraspAnalysis& b = a.grasps[1];
  ASSERT_TRUE(c.contacts.found && b.contacts.found);
  EXPECT_NEAR(b.contacts.pivot_G.x() - c.contacts.pivot_G.x(), 0.02, 1e-9);
  EXPECT_LT((c.lift.tau_G - b.lift.tau_G).norm(), 1e-12);
  EXPECT_LT((c.slide.tau_G - b.slide.tau_G).norm(), 1e-12);
  EXPECT_NEAR(c.lift.margin, b.lift.margin, 1e-12);
  // About G's origin instead, the backed-off grasp would carry m·g·x_pivot ≈ 0.06 N·m more
  // about its closing axis, half the dome pads' limit.
  const Pose X_WG = can.X_WO * backed.X_OG;
  const Eigen::Vector3d about_origin =
      LiftTorque_G(X_WG.linear(), X_WG.translation(), can.X_WO * can.props_O.com_m, 0.35);
  EXPECT_GT(b.contacts.pivot_G.x(), 0.015);
  EXPECT_NEAR((about_origin - b.lift.tau_G).y(), 0.35 * kGravity * b.contacts.pivot_G.x(), 1e-9);
}

TEST(SupportOf, BoxStandsOnItsFourCorners) {
  const ObjectModel box = OnePart("box", Shape::kBox, {0.02, 0.03, 0.05}, 0.2);
  const SupportRegion s = SupportOf(box, box.X_WO);
  ASSERT_EQ(s.hull_W.size(), 4u);
  EXPECT_NEAR(s.z_W, 0.0, 1e-12);
  for (const Eigen::Vector2d& p : s.hull_W) {
    EXPECT_NEAR(std::abs(p.x()), 0.02, 1e-12);
    EXPECT_NEAR(std::abs(p.y()), 0.03, 1e-12);
  }
}

TEST(SupportOf, LyingCylinderRestsOnANarrowStrip) {
  ObjectModel rod = OnePart("rod", Shape::kCylinder, {0.01, 0.1, 0}, 0.1);
  rod.X_WO.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rod.X_WO.translation() = Eigen::Vector3d(0, 0, 0.01);
  const SupportRegion s = SupportOf(rod, rod.X_WO, 1e-3);
  double xmin = 1, xmax = -1, ymax = 0;
  for (const Eigen::Vector2d& p : s.hull_W) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymax = std::max(ymax, std::abs(p.y()));
  }
  EXPECT_NEAR(xmin, -0.1, 1e-9);
  EXPECT_NEAR(xmax, 0.1, 1e-9);
  EXPECT_LT(ymax, std::sqrt(2 * 0.01 * 1e-3) + 1e-9);  // the band 1 mm above the lowest line
}

TEST(ConvexHull2d, DropsInteriorAndCollinearPoints) {
  const auto h = ConvexHull2d({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  EXPECT_EQ(h.size(), 4u);
}

TEST(ClipLine, ClipsAgainstASquareAndMissesOutside) {
  const std::vector<Eigen::Vector2d> sq{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const LineClip c = ClipLine(sq, {-3, 0}, {1, 0});
  EXPECT_NEAR(c.lo, 2.0, 1e-9);
  EXPECT_NEAR(c.hi, 4.0, 1e-9);
  EXPECT_TRUE(ClipLine(sq, {-3, 2}, {1, 0}).empty());
  EXPECT_TRUE(InConvexPolygon(sq, {0.5, -0.5}));
  EXPECT_FALSE(InConvexPolygon(sq, {1.5, 0}));
  // A segment is thickened by the slack.
  const std::vector<Eigen::Vector2d> seg{{-1, 0}, {1, 0}};
  EXPECT_TRUE(InConvexPolygon(seg, {0.3, 0.0005}, 0.001));
  EXPECT_FALSE(InConvexPolygon(seg, {0.3, 0.002}, 0.001));
}

}  // namespace
}  // namespace graspscore

#include "analyzer/com_estimate.h"

#include <gtest/gtest.h>

#include <vector>

#include "analyzer/error.h"

namespace graspscore {
namespace {

struct Box {
  Eigen::Vector3d lo, hi;
  bool Inside(const Eigen::Vector3d& p) const { return (p.array() > lo.array() + 1e-9).all() && (p.array() < hi.array() - 1e-9).all(); }
  double Volume() const { return (hi - lo).prod(); }
  Eigen::Vector3d Centre() const { return 0.5 * (lo + hi); }
};

// Points every 2 mm on the faces of the boxes a camera in direction `towards_camera` sees
// (outward normal towards it), leaving out points inside another box; no occlusion otherwise.
std::vector<Eigen::Vector3d> VisibleCloud(const std::vector<Box>& boxes, const Eigen::Vector3d& towards_camera) {
  std::vector<Eigen::Vector3d> cloud;
  for (const Box& b : boxes)
    for (int axis = 0; axis < 3; ++axis)
      for (int side : {-1, 1}) {
        if (side * towards_camera[axis] <= 0) continue;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (double a = b.lo[u]; a <= b.hi[u] + 1e-9; a += 0.002)
          for (double c = b.lo[v]; c <= b.hi[v] + 1e-9; c += 0.002) {
            Eigen::Vector3d p;
            p[axis] = side > 0 ? b.hi[axis] : b.lo[axis];
            p[u] = a, p[v] = c;
            bool hidden = false;
            for (const Box& o : boxes) hidden = hidden || (&o != &b && o.Inside(p));
            if (!hidden && p.z() > 0) cloud.push_back(p);
          }
      }
  return cloud;
}

Eigen::Vector3d Centroid(const std::vector<Box>& boxes) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  double v = 0;
  for (const Box& b : boxes) m += b.Volume() * b.Centre(), v += b.Volume();
  return m / v;
}

// A box on the table seen from one oblique camera (its top and two sides): the visible points'
// centroid lies on the seen side, high; the surface completed to the table finds the centre.
TEST(GeometricCom, ABoxSeenFromOneSideIsCompletedToItsCentre) {
  const std::vector<Box> box = {{{-0.04, -0.03, 0}, {0.04, 0.03, 0.10}}};
  const std::vector<Eigen::Vector3d> cloud = VisibleCloud(box, Eigen::Vector3d(1, -0.7, 0.8));
  const Eigen::Vector3d truth = Centroid(box);
  const double trivial = (VisiblePointsCentroid(cloud, "box") - truth).norm();
  const double geometric = (GeometricCom(cloud, GeometricComParams{}, "box") - truth).norm();
  EXPECT_GT(trivial, 0.015);
  EXPECT_LT(geometric, 0.004);
}

// A hammer-like shape (a tall head at one end of a low handle), seen from either side: the
// completion finds the centroid within 5 mm, closer than the visible points' centroid.
TEST(GeometricCom, AHammerShapeKeepsItsCentroidNearItsHead) {
  const std::vector<Box> hammer = {{{0.0, -0.015, 0}, {0.03, 0.015, 0.06}}, {{0.03, -0.01, 0}, {0.20, 0.01, 0.02}}};
  const Eigen::Vector3d truth = Centroid(hammer);
  for (const Eigen::Vector3d& camera : {Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(-1, 0.5, 1.2)}) {
    const std::vector<Eigen::Vector3d> cloud = VisibleCloud(hammer, camera);
    const double trivial = (VisiblePointsCentroid(cloud, "hammer") - truth).norm();
    const double geometric = (GeometricCom(cloud, GeometricComParams{}, "hammer") - truth).norm();
    EXPECT_LT(geometric, 0.005) << camera.transpose();
    EXPECT_LT(geometric, trivial) << camera.transpose() << ": trivial " << trivial << ", geometric " << geometric;
  }
}

TEST(GeometricCom, BadCloudsAreInputErrors) {
  EXPECT_THROW(GeometricCom({}, GeometricComParams{}, "c"), InputError);
  EXPECT_THROW(GeometricCom({Eigen::Vector3d(0, 0, -0.1)}, GeometricComParams{}, "c"), InputError);
  EXPECT_THROW(VisiblePointsCentroid({Eigen::Vector3d(0, std::nan(""), 0)}, "c"), InputError);
}

}  // namespace
}  // namespace graspscore

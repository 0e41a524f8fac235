#include "analyzer/geometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace graspscore {
namespace {

constexpr double kPi = std::numbers::pi;

Pose MakePose(const Eigen::Vector3d& p, const Eigen::AngleAxisd& r = Eigen::AngleAxisd::Identity()) {
  Pose X = Pose::Identity();
  X.linear() = r.toRotationMatrix();
  X.translation() = p;
  return X;
}

Part Primitive(Shape shape, const Eigen::Vector3d& size, const Pose& X_OP = Pose::Identity()) {
  Part p;
  p.shape = shape;
  p.size_m = size;
  p.X_OP = X_OP;
  return p;
}

// A cube mesh of half extent h (12 triangles, counter-clockwise from outside unless
// `inverted`).
Part CubeMesh(double h, bool inverted = false, const Pose& X_OP = Pose::Identity()) {
  Part p;
  p.shape = Shape::kMesh;
  p.X_OP = X_OP;
  for (int i = 0; i < 8; ++i)
    p.mesh.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    p.mesh.faces.emplace_back(q[0], q[1], q[2]);
    p.mesh.faces.emplace_back(q[0], q[2], q[3]);
  }
  if (inverted)
    for (auto& f : p.mesh.faces) std::swap(f[1], f[2]);
  return p;
}

ObjectModel Object(std::vector<Part> parts) {
  ObjectModel o;
  o.name = "test";
  o.parts = std::move(parts);
  return o;
}

// Distance of a point in P to a shape's surface, written independently of geometry.cc.
double SurfaceDistance(const Part& part, const Eigen::Vector3d& q) {
  const Eigen::Vector3d& s = part.size_m;
  switch (part.shape) {
    case Shape::kBox: {
      const Eigen::Vector3d d = q.cwiseAbs() - s;
      const double outside = d.cwiseMax(0.0).norm();
      return outside > 0 ? outside : -d.maxCoeff();
    }
    case Shape::kSphere:
      return std::abs(q.norm() - s.x());
    case Shape::kCylinder: {
      const double dr = std::hypot(q.x(), q.y()) - s.x(), dz = std::abs(q.z()) - s.y();
      if (dr <= 0 && dz <= 0) return std::min(-dr, -dz);
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case Shape::kCapsule: {
      const Eigen::Vector3d c(0, 0, std::clamp(q.z(), -s.y(), s.y()));
      return std::abs((q - c).norm() - s.x());
    }
    case Shape::kMesh:
      break;
  }
  return 0.0;
}

std::string Name(Shape s) {
  const char* names[] = {"box", "cylinder", "capsule", "sphere", "mesh"};
  return names[static_cast<int>(s)];
}

TEST(Uniform01, InRangeAndReproducible) {
  std::mt19937_64 a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const double x = Uniform01(a);
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    EXPECT_EQ(x, Uniform01(b));
  }
}

TEST(PartSurfaceArea, EveryShape) {
  EXPECT_NEAR(PartSurfaceArea(Primitive(Shape::kBox, {0.1, 0.2, 0.3})),
              8 * (0.02 + 0.06 + 0.03), 1e-12);
  EXPECT_NEAR(PartSurfaceArea(Primitive(Shape::kSphere, {0.1, 0, 0})), 4 * kPi * 0.01, 1e-12);
  EXPECT_NEAR(PartSurfaceArea(Primitive(Shape::kCylinder, {0.1, 0.2, 0})),
              2 * kPi * 0.1 * 0.4 + 2 * kPi * 0.01, 1e-12);
  EXPECT_NEAR(PartSurfaceArea(Primitive(Shape::kCapsule, {0.1, 0.2, 0})),
              2 * kPi * 0.1 * 0.4 + 4 * kPi * 0.01, 1e-12);
  EXPECT_NEAR(PartSurfaceArea(CubeMesh(0.05)), 6 * 0.01, 1e-12);
}

TEST(SampleSurface, PointsOnSurfaceWithOutwardNormals) {
  const Pose X_OP = MakePose({0.1, -0.2, 0.05}, Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  for (const Part& part :
       {Primitive(Shape::kBox, {0.03, 0.02, 0.01}, X_OP), Primitive(Shape::kSphere, {0.04, 0, 0}, X_OP),
        Primitive(Shape::kCylinder, {0.02, 0.05, 0}, X_OP),
        Primitive(Shape::kCapsule, {0.02, 0.05, 0}, X_OP), CubeMesh(0.03, false, X_OP),
        CubeMesh(0.03, true, X_OP)}) {
    SCOPED_TRACE(Name(part.shape));
    const ObjectModel object = Object({part});
    std::mt19937_64 rng(3);
    const auto points = SampleSurface(object, 500, rng);
    ASSERT_EQ(points.size(), 500u);
    for (const SurfacePoint& sp : points) {
      EXPECT_EQ(sp.part, 0);
      EXPECT_NEAR(sp.n_O.norm(), 1.0, 1e-9);
      if (part.shape != Shape::kMesh) {
        EXPECT_LT(SurfaceDistance(part, part.X_OP.inverse() * sp.p_O), 1e-9);
      }
      EXPECT_TRUE(PointInsidePart(part, sp.p_O - 1e-4 * sp.n_O, 0.0));
      EXPECT_FALSE(PointInsidePart(part, sp.p_O + 1e-4 * sp.n_O, 0.0));
    }
  }
}

TEST(SampleSurface, AreaWeightedAndDeterministic) {
  // Part 1 has four times the area of part 0.
  const ObjectModel object =
      Object({Primitive(Shape::kSphere, {0.01, 0, 0}), Primitive(Shape::kSphere, {0.02, 0, 0}, MakePose({1, 0, 0}))});
  std::mt19937_64 a(11), b(11);
  const auto pa = SampleSurface(object, 5000, a);
  const auto pb = SampleSurface(object, 5000, b);
  int on_big = 0;
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].p_O, pb[i].p_O);
    on_big += pa[i].part == 1;
  }
  EXPECT_NEAR(on_big / 5000.0, 0.8, 0.03);
  std::mt19937_64 c(12);
  EXPECT_NE(SampleSurface(object, 1, c)[0].p_O, pa[0].p_O);
}

TEST(PointInsidePart, EveryShape) {
  const Pose X_OP = MakePose({0.5, 0, 0}, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  // Turned by π/2 about y: the part's z axis is O's +x.
  const Part cyl = Primitive(Shape::kCylinder, {0.02, 0.05, 0}, X_OP);
  EXPECT_TRUE(PointInsidePart(cyl, {0.54, 0.0, 0.01}, 0.0));
  EXPECT_FALSE(PointInsidePart(cyl, {0.56, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(PointInsidePart(cyl, {0.54, 0.0, 0.01}, 0.015));
  const Part cap = Primitive(Shape::kCapsule, {0.02, 0.05, 0}, X_OP);
  EXPECT_TRUE(PointInsidePart(cap, {0.565, 0.0, 0.0}, 0.0));
  EXPECT_FALSE(PointInsidePart(cap, {0.565, 0.0, 0.015}, 0.0));
  const Part box = Primitive(Shape::kBox, {0.01, 0.02, 0.03});
  EXPECT_TRUE(PointInsidePart(box, {0.009, 0.019, -0.029}, 0.0));
  EXPECT_FALSE(PointInsidePart(box, {0.009, 0.019, -0.029}, 0.002));
  EXPECT_FALSE(PointInsidePart(box, {0.011, 0, 0}, 0.0));
  const Part sphere = Primitive(Shape::kSphere, {0.03, 0, 0});
  EXPECT_TRUE(PointInsidePart(sphere, {0.02, 0.02, 0}, 0.0));
  EXPECT_FALSE(PointInsidePart(sphere, {0.03, 0.02, 0}, 0.0));
  for (const bool inverted : {false, true}) {
    const Part mesh = CubeMesh(0.02, inverted);
    EXPECT_TRUE(PointInsidePart(mesh, {0.019, -0.019, 0.0}, 0.0));
    EXPECT_FALSE(PointInsidePart(mesh, {0.021, 0.0, 0.0}, 0.0));
    EXPECT_FALSE(PointInsidePart(mesh, {0.019, 0.0, 0.0}, 0.002));
  }
}

void ExpectSpan(const Part& part, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double t_in, double t_out, const Eigen::Vector3d& n_in,
                const Eigen::Vector3d& n_out) {
  const auto span = RaySpanOfPart(part, 4, o, d);
  ASSERT_TRUE(span.has_value());
  EXPECT_EQ(span->part, 4);
  EXPECT_NEAR(span->t_in, t_in, 1e-9);
  EXPECT_NEAR(span->t_out, t_out, 1e-9);
  EXPECT_LT((span->n_in - n_in).norm(), 1e-9) << span->n_in.transpose();
  EXPECT_LT((span->n_out - n_out).norm(), 1e-9) << span->n_out.transpose();
}

TEST(RaySpanOfPart, Box) {
  const Part box = Primitive(Shape::kBox, {0.01, 0.02, 0.03}, MakePose({1, 0, 0}));
  ExpectSpan(box, {0.5, 0.005, 0}, {1, 0, 0}, 0.49, 0.51, {-1, 0, 0}, {1, 0, 0});
  ExpectSpan(box, {1, 0.005, 1}, {0, 0, -1}, 0.97, 1.03, {0, 0, 1}, {0, 0, -1});
  EXPECT_FALSE(RaySpanOfPart(box, 0, {0.5, 0.021, 0}, {1, 0, 0}).has_value());
  // Across a box turned 45° about z, just beside its corners.
  const Part turned = Primitive(Shape::kBox, {0.01, 0.01, 0.01},
                                MakePose({0, 0, 0}, Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ())));
  const double r = 0.01 * std::sqrt(2.0);
  ExpectSpan(turned, {-1, 0.001, 0}, {1, 0, 0}, 1 - r + 0.001, 1 + r - 0.001,
             Eigen::Vector3d(-1, 1, 0).normalized(), Eigen::Vector3d(1, 1, 0).normalized());
}

TEST(RaySpanOfPart, Sphere) {
  const Part s = Primitive(Shape::kSphere, {0.05, 0, 0}, MakePose({0, 0, 1}));
  ExpectSpan(s, {0, 0, 0}, {0, 0, 1}, 0.95, 1.05, {0, 0, -1}, {0, 0, 1});
  ExpectSpan(s, {0, 0, 1}, {1, 0, 0}, -0.05, 0.05, {-1, 0, 0}, {1, 0, 0});
  EXPECT_FALSE(RaySpanOfPart(s, 0, {0.06, 0, 0}, {0, 0, 1}).has_value());
}

TEST(RaySpanOfPart, Cylinder) {
  const Part c = Primitive(Shape::kCylinder, {0.02, 0.05, 0});
  // Across the side.
  ExpectSpan(c, {-1, 0, 0.01}, {1, 0, 0}, 0.98, 1.02, {-1, 0, 0}, {1, 0, 0});
  // Along the axis, through both caps.
  ExpectSpan(c, {0.01, 0, -1}, {0, 0, 1}, 0.95, 1.05, {0, 0, -1}, {0, 0, 1});
  // In through a cap, out through the side.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, -1).normalized();
  const auto span = RaySpanOfPart(c, 0, {0, 0, 0.06}, d);
  ASSERT_TRUE(span);
  EXPECT_NEAR(span->t_in, 0.01 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(span->t_out, 0.08 * std::sqrt(2.0) - 0.06 * std::sqrt(2.0), 1e-9);
  EXPECT_LT((span->n_in - Eigen::Vector3d(0, 0, 1)).norm(), 1e-9);
  EXPECT_LT((span->n_out - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
  // Misses above the cap and beside the side.
  EXPECT_FALSE(RaySpanOfPart(c, 0, {-1, 0, 0.051}, {1, 0, 0}).has_value());
  EXPECT_FALSE(RaySpanOfPart(c, 0, {0.021, 0, -1}, {0, 0, 1}).has_value());
}

TEST(RaySpanOfPart, Capsule) {
  const Part c = Primitive(Shape::kCapsule, {0.02, 0.05, 0}, MakePose({0, 0, 0}, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX())));
  // Part z is O's −y: along the axis, through both hemispheres.
  ExpectSpan(c, {0, -1, 0}, {0, 1, 0}, 0.93, 1.07, {0, -1, 0}, {0, 1, 0});
  // Across the cylindrical body.
  ExpectSpan(c, {-1, 0.03, 0}, {1, 0, 0}, 0.98, 1.02, {-1, 0, 0}, {1, 0, 0});
  // Across a hemisphere off its centre: x² + 0.01² = 0.02².
  const double x = std::sqrt(0.02 * 0.02 - 0.01 * 0.01);
  ExpectSpan(c, {-1, 0.06, 0}, {1, 0, 0}, 1 - x, 1 + x, Eigen::Vector3d(-x, 0.01, 0) / 0.02,
             Eigen::Vector3d(x, 0.01, 0) / 0.02);
  EXPECT_FALSE(RaySpanOfPart(c, 0, {-1, 0.0705, 0}, {1, 0, 0}).has_value());
}

TEST(RaySpanOfPart, Mesh) {
  for (const bool inverted : {false, true}) {
    const Part m = CubeMesh(0.02, inverted, MakePose({0, 0, 0.5}));
    ExpectSpan(m, {0.005, 0.003, 0}, {0, 0, 1}, 0.48, 0.52, {0, 0, -1}, {0, 0, 1});
    // Through an edge and a vertex still gives the span.
    ExpectSpan(m, {0.02, 0.0, 0}, {0, 0, 1}, 0.48, 0.52, {0, 0, -1}, {0, 0, 1});
    const Eigen::Vector3d d = Eigen::Vector3d(1, 1, 1).normalized();
    const auto span = RaySpanOfPart(m, 0, Eigen::Vector3d(0, 0, 0.5) - d, d);
    ASSERT_TRUE(span);
    EXPECT_NEAR(span->t_in, 1 - 0.02 * std::sqrt(3.0), 1e-9);
    EXPECT_NEAR(span->t_out, 1 + 0.02 * std::sqrt(3.0), 1e-9);
    EXPECT_FALSE(RaySpanOfPart(m, 0, {0.021, 0, 0}, {0, 0, 1}).has_value());
  }
}

TEST(RayCast, FirstHitAndInside) {
  const ObjectModel object =
      Object({Primitive(Shape::kBox, {0.01, 0.01, 0.01}, MakePose({0.5, 0, 0})),
              Primitive(Shape::kSphere, {0.02, 0, 0}, MakePose({0.2, 0, 0}))});
  auto hit = RayCast(object, {0, 0, 0}, {1, 0, 0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 1);
  EXPECT_NEAR(hit->t, 0.18, 1e-12);
  EXPECT_LT((hit->n_O - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_FALSE(hit->started_inside);
  EXPECT_FALSE(RayCast(object, {0, 0, 0}, {1, 0, 0}, 0.17).has_value());
  hit = RayCast(object, {0.3, 0, 0}, {1, 0, 0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, 0);
  EXPECT_NEAR(hit->p_O.x(), 0.49, 1e-12);
  hit = RayCast(object, {0.5, 0, 0}, {0, 1, 0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_TRUE(hit->started_inside);
  EXPECT_EQ(hit->t, 0.0);
  EXPECT_FALSE(RayCast(object, {0.3, 0, 0}, {-1, 0, 0}, 0.05).has_value());
}

TEST(RayExit, ThroughOverlappingPartsStopsAtGaps) {
  // A handle (cylinder along x) pushed into a head (box); a separate box beyond a gap.
  Part handle = Primitive(Shape::kCylinder, {0.01, 0.05, 0},
                          MakePose({0, 0, 0}, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY())));
  const Part head = Primitive(Shape::kBox, {0.02, 0.03, 0.02}, MakePose({0.06, 0, 0}));
  const Part beyond = Primitive(Shape::kBox, {0.01, 0.01, 0.01}, MakePose({0.2, 0, 0}));
  const ObjectModel object = Object({handle, head, beyond});
  // From the handle's far end, in along +x: through the handle into the head, out at 0.08.
  auto exit = RayExit(object, {-0.05, 0.0, 0.0}, {1, 0, 0});
  ASSERT_TRUE(exit);
  EXPECT_NEAR(exit->p_O.x(), 0.08, 1e-9);
  EXPECT_EQ(exit->part, 1);
  EXPECT_LT((exit->n_O - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
  // Across the handle only.
  exit = RayExit(object, {0.0, 0.01, 0.0}, {0, -1, 0});
  ASSERT_TRUE(exit);
  EXPECT_NEAR(exit->t, 0.02, 1e-9);
  EXPECT_EQ(exit->part, 0);
  // A ray that does not enter the object at its origin.
  EXPECT_FALSE(RayExit(object, {0.0, 0.02, 0.0}, {0, -1, 0}).has_value());
}

ConvexShape Shaped(const Part& p) { return PartShape(p); }

OrientedBox Box(const Eigen::Vector3d& c, const Eigen::Vector3d& h,
                const Eigen::AngleAxisd& r = Eigen::AngleAxisd::Identity()) {
  return {MakePose(c, r), h};
}

TEST(Gjk, BoxAgainstEveryShapeSeparatedAndOverlapping) {
  const OrientedBox box = Box({0, 0, 0}, {0.01, 0.02, 0.03});
  const ConvexShape b = BoxShape(box);
  struct Case {
    Part part;
    double distance;  // expected; 0 when overlapping
  };
  const Eigen::AngleAxisd along_x(kPi / 2, Eigen::Vector3d::UnitY());  // part z → O x
  const std::vector<Case> cases{
      {Primitive(Shape::kBox, {0.01, 0.01, 0.01}, MakePose({0.05, 0, 0})), 0.03},
      {Primitive(Shape::kBox, {0.01, 0.01, 0.01}, MakePose({0.015, 0.01, 0})), 0.0},
      // A box turned 45° about z: its edge is 0.01·√2 from its centre.
      {Primitive(Shape::kBox, {0.01, 0.01, 0.01},
                 MakePose({0.05, 0, 0}, Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()))),
       0.04 - 0.01 * std::sqrt(2.0)},
      {Primitive(Shape::kSphere, {0.01, 0, 0}, MakePose({0.05, 0, 0})), 0.03},
      // Off the box's corner (0.01, 0.02, 0.03): distance √(3·0.01²) − 0.01.
      {Primitive(Shape::kSphere, {0.01, 0, 0}, MakePose({0.02, 0.03, 0.04})),
       0.01 * std::sqrt(3.0) - 0.01},
      {Primitive(Shape::kSphere, {0.01, 0, 0}, MakePose({0.0, 0.025, 0.0})), 0.0},
      {Primitive(Shape::kCylinder, {0.01, 0.02, 0}, MakePose({0.05, 0, 0})), 0.03},
      {Primitive(Shape::kCylinder, {0.01, 0.02, 0}, MakePose({0.05, 0, 0}, along_x)), 0.02},
      {Primitive(Shape::kCylinder, {0.01, 0.02, 0}, MakePose({0.025, 0, 0}, along_x)), 0.0},
      {Primitive(Shape::kCapsule, {0.01, 0.02, 0}, MakePose({0.05, 0, 0}, along_x)), 0.01},
      {Primitive(Shape::kCapsule, {0.01, 0.02, 0}, MakePose({0, 0, 0.07})), 0.01},
      {Primitive(Shape::kCapsule, {0.01, 0.02, 0}, MakePose({0, 0, 0.055})), 0.0},
      {CubeMesh(0.01, false, MakePose({0, 0.05, 0})), 0.02},
      {CubeMesh(0.01, false,
                MakePose({0, 0.05, 0}, Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitX()))),
       0.03 - 0.01 * std::sqrt(2.0)},
      {CubeMesh(0.01, false, MakePose({0, 0.025, 0.025})), 0.0},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE("case " + std::to_string(i) + " " + Name(cases[i].part.shape));
    const ConvexShape s = Shaped(cases[i].part);
    EXPECT_NEAR(GjkDistance(b, s), cases[i].distance, 1e-7);
    EXPECT_NEAR(GjkDistance(s, b), cases[i].distance, 1e-7);
    EXPECT_EQ(GjkIntersect(b, s), cases[i].distance == 0.0);
    EXPECT_EQ(GjkIntersect(s, b), cases[i].distance == 0.0);
    EXPECT_EQ(BoxPenetratesPart(box, cases[i].part, 1e-4), cases[i].distance == 0.0);
  }
}

TEST(Gjk, CurvedPairsMatchClosedForms) {
  const ConvexShape a = Shaped(Primitive(Shape::kSphere, {0.02, 0, 0}));
  const ConvexShape b = Shaped(Primitive(Shape::kSphere, {0.01, 0, 0}, MakePose({0.03, 0.04, 0})));
  EXPECT_NEAR(GjkDistance(a, b), 0.02, 1e-9);
  // Two crossed cylinders (axes along x and y), 0.1 apart in z.
  const ConvexShape cx = Shaped(Primitive(Shape::kCylinder, {0.01, 0.1, 0},
                                          MakePose({0, 0, 0}, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()))));
  const ConvexShape cy = Shaped(Primitive(Shape::kCylinder, {0.02, 0.1, 0},
                                          MakePose({0, 0, 0.1}, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()))));
  EXPECT_NEAR(GjkDistance(cx, cy), 0.07, 1e-7);
  const ConvexShape cap = Shaped(Primitive(Shape::kCapsule, {0.01, 0.05, 0}, MakePose({0, 0, 0.03})));
  EXPECT_EQ(GjkDistance(cx, cap), 0.0);
}

// Exact box–box overlap by the separating axis theorem (15 axes).
bool BoxesOverlapSat(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Matrix3d& Ra = a.X_AB.linear();
  const Eigen::Matrix3d& Rb = b.X_AB.linear();
  const Eigen::Vector3d t = b.X_AB.translation() - a.X_AB.translation();
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) {
    axes.push_back(Ra.col(i));
    axes.push_back(Rb.col(i));
    for (int j = 0; j < 3; ++j) axes.push_back(Ra.col(i).cross(Rb.col(j)));
  }
  for (const Eigen::Vector3d& axis : axes) {
    if (axis.norm() < 1e-9) continue;
    const Eigen::Vector3d n = axis.normalized();
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += a.half_extents_m[i] * std::abs(Ra.col(i).dot(n));
      rb += b.half_extents_m[i] * std::abs(Rb.col(i).dot(n));
    }
    if (std::abs(t.dot(n)) > ra + rb) return false;
  }
  return true;
}

Eigen::AngleAxisd RandomRotation(std::mt19937_64& rng) {
  Eigen::Vector3d axis(Uniform01(rng) - 0.5, Uniform01(rng) - 0.5, Uniform01(rng) - 0.5);
  return Eigen::AngleAxisd(2 * kPi * Uniform01(rng), axis.normalized());
}

TEST(Gjk, RandomBoxPairsAgreeWithSat) {
  std::mt19937_64 rng(5);
  int overlapping = 0;
  for (int k = 0; k < 2000; ++k) {
    const OrientedBox a = Box({0, 0, 0}, {0.01 + 0.03 * Uniform01(rng), 0.01 + 0.03 * Uniform01(rng), 0.002 + 0.03 * Uniform01(rng)},
                              RandomRotation(rng));
    const Eigen::Vector3d c(0.12 * (Uniform01(rng) - 0.5), 0.12 * (Uniform01(rng) - 0.5), 0.12 * (Uniform01(rng) - 0.5));
    const OrientedBox b = Box(c, {0.005 + 0.03 * Uniform01(rng), 0.005 + 0.03 * Uniform01(rng), 0.005 + 0.03 * Uniform01(rng)},
                              RandomRotation(rng));
    const bool sat = BoxesOverlapSat(a, b);
    overlapping += sat;
    EXPECT_EQ(GjkIntersect(BoxShape(a), BoxShape(b)), sat) << "pair " << k;
    EXPECT_EQ(GjkDistance(BoxShape(a), BoxShape(b)) == 0.0, sat) << "pair " << k;
    EXPECT_EQ(BoxesOverlap(a, b), sat) << "pair " << k;
  }
  EXPECT_GT(overlapping, 300);
  EXPECT_LT(overlapping, 1700);
}

TEST(Gjk, RandomBoxSphereDistanceIsExact) {
  std::mt19937_64 rng(9);
  for (int k = 0; k < 1000; ++k) {
    const OrientedBox box = Box({0, 0, 0}, {0.01 + 0.03 * Uniform01(rng), 0.01 + 0.03 * Uniform01(rng), 0.01 + 0.03 * Uniform01(rng)},
                                RandomRotation(rng));
    const Eigen::Vector3d c(0.2 * (Uniform01(rng) - 0.5), 0.2 * (Uniform01(rng) - 0.5), 0.2 * (Uniform01(rng) - 0.5));
    const double r = 0.005 + 0.02 * Uniform01(rng);
    const Eigen::Vector3d q = box.X_AB.inverse() * c;
    const double to_box = (q.cwiseAbs() - box.half_extents_m).cwiseMax(0.0).norm();
    const double expected = std::max(0.0, to_box - r);
    const double gjk = GjkDistance(BoxShape(box), Shaped(Primitive(Shape::kSphere, {r, 0, 0}, MakePose(c))));
    EXPECT_NEAR(gjk, expected, 1e-7) << "pair " << k;
  }
}

TEST(BoxPenetratesPart, HonoursTheTolerance) {
  const Part wall = Primitive(Shape::kBox, {0.01, 0.1, 0.1}, MakePose({0.01, 0, 0}));  // x ∈ [0, 0.02]
  const double tol = 1e-3;
  // Box reaching into the wall by 0.5 tol: allowed; by 2 tol: a collision.
  EXPECT_FALSE(BoxPenetratesPart(Box({-0.01 + 0.5 * tol, 0, 0}, {0.01, 0.01, 0.01}), wall, tol));
  EXPECT_TRUE(BoxPenetratesPart(Box({-0.01 + 2 * tol, 0, 0}, {0.01, 0.01, 0.01}), wall, tol));
  EXPECT_TRUE(BoxPenetratesPart(Box({-0.01 + 0.5 * tol, 0, 0}, {0.01, 0.01, 0.01}), wall, 0.0));
  const ObjectModel object = Object({Primitive(Shape::kSphere, {0.01, 0, 0}, MakePose({1, 0, 0})), wall});
  const auto bounds = PartBounds(object);
  EXPECT_EQ(BoxPenetratesObject(Box({-0.01 + 2 * tol, 0, 0}, {0.01, 0.01, 0.01}), object, bounds, tol), 1);
  EXPECT_EQ(BoxPenetratesObject(Box({-0.02, 0, 0}, {0.01, 0.01, 0.01}), object, bounds, tol), -1);
}

TEST(PartBounds, ContainEverySurfacePoint) {
  const Pose X_OP = MakePose({0.1, 0.2, 0.3}, Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  const ObjectModel object = Object({Primitive(Shape::kBox, {0.03, 0.02, 0.01}, X_OP),
                                     Primitive(Shape::kCylinder, {0.02, 0.05, 0}, X_OP),
                                     Primitive(Shape::kCapsule, {0.02, 0.05, 0}, X_OP),
                                     Primitive(Shape::kSphere, {0.02, 0, 0}, X_OP),
                                     CubeMesh(0.02, false, X_OP)});
  const auto bounds = PartBounds(object);
  std::mt19937_64 rng(1);
  for (const SurfacePoint& sp : SampleSurface(object, 2000, rng)) {
    const PartBound& b = bounds[sp.part];
    EXPECT_LE((sp.p_O - b.center_O).norm(), b.radius_m + 1e-12);
    const Eigen::Vector3d q = b.box_O.X_AB.inverse() * sp.p_O;
    EXPECT_LE((q.cwiseAbs() - b.box_O.half_extents_m).maxCoeff(), 1e-12);
  }
}

TEST(RayCast, BoundsOnlySkipWork) {
  const Pose X_OP = MakePose({0.02, 0.0, 0.01}, Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  const ObjectModel object = Object({Primitive(Shape::kBox, {0.03, 0.02, 0.01}),
                                     Primitive(Shape::kCylinder, {0.02, 0.05, 0}, X_OP),
                                     Primitive(Shape::kSphere, {0.02, 0, 0}, MakePose({0.05, 0, 0})),
                                     CubeMesh(0.02, false, MakePose({-0.04, 0.01, 0}))});
  const auto bounds = PartBounds(object);
  std::mt19937_64 rng(4);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d o(0.2 * (Uniform01(rng) - 0.5), 0.2 * (Uniform01(rng) - 0.5), 0.2 * (Uniform01(rng) - 0.5));
    const Eigen::Vector3d d = Eigen::Vector3d(Uniform01(rng) - 0.5, Uniform01(rng) - 0.5, Uniform01(rng) - 0.5).normalized();
    const auto plain = RayCast(object, o, d, 0.2), bounded = RayCast(object, o, d, 0.2, &bounds);
    ASSERT_EQ(plain.has_value(), bounded.has_value()) << k;
    if (!plain) continue;
    ++hits;
    EXPECT_EQ(plain->t, bounded->t);
    EXPECT_EQ(plain->part, bounded->part);
    const auto exit_plain = RayExit(object, plain->p_O, d), exit_bounded = RayExit(object, plain->p_O, d, 1e-6, &bounds);
    ASSERT_EQ(exit_plain.has_value(), exit_bounded.has_value()) << k;
    if (exit_plain) {
      EXPECT_EQ(exit_plain->t, exit_bounded->t);
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(BoxBelowTable, LowestCorner) {
  const OrientedBox flat = Box({0, 0, 0.011}, {0.02, 0.02, 0.01});
  EXPECT_NEAR(BoxLowestZ(flat), 0.001, 1e-12);
  EXPECT_FALSE(BoxBelowTable(flat, 0.0));
  const OrientedBox tilted = Box({0, 0, 0.011}, {0.02, 0.02, 0.01},
                                 Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(BoxLowestZ(tilted), 0.011 - 0.03 / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(BoxBelowTable(tilted, 1e-3));
  EXPECT_FALSE(BoxBelowTable(Box({0, 0, 0.0095}, {0.01, 0.01, 0.01}), 1e-3));
}

}  // namespace
}  // namespace graspscore

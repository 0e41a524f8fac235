#include "analyzer/mass_properties.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "analyzer/error.h"

namespace graspscore {
namespace {

constexpr double kPi = std::numbers::pi;

void ExpectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(a(r, c), b(r, c), tol) << "entry (" << r << ", " << c << ")";
}

void ExpectVectorNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

Part Primitive(Shape shape, Eigen::Vector3d size) {
  Part p;
  p.name = ShapeName(shape);
  p.shape = shape;
  p.size_m = size;
  return p;
}

// Closed box mesh with half extents h centred at c, faces counter-clockwise from outside.
TriangleMesh BoxMesh(const Eigen::Vector3d& h, const Eigen::Vector3d& c) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                             (i & 4) ? h.z() : -h.z()));
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.faces.emplace_back(q[0], q[1], q[2]);
    m.faces.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

std::string ThrownMessage(const TriangleMesh& mesh, const std::string& where) {
  try {
    MeshMassProperties(mesh, 1000.0, where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MassPropertiesTest, BoxClosedForm) {
  const Part box = Primitive(Shape::kBox, {0.1, 0.2, 0.3});
  const MassProperties mp = ShapeMassProperties(box, 500.0, "box");
  // m = ρ (2a)(2b)(2c); I_xx = m ((2b)² + (2c)²) / 12.
  const double m = 500.0 * 0.2 * 0.4 * 0.6;
  EXPECT_NEAR(mp.mass_kg, 24.0, 1e-12);
  EXPECT_NEAR(PartVolume(box, "box"), 0.048, 1e-15);
  ExpectVectorNear(mp.com_m, Eigen::Vector3d::Zero(), 1e-15);
  const Eigen::Matrix3d I =
      Eigen::Vector3d(m * (0.16 + 0.36) / 12, m * (0.04 + 0.36) / 12, m * (0.04 + 0.16) / 12)
          .asDiagonal();
  ExpectMatrixNear(mp.inertia_kgm2, I, 1e-12);
}

TEST(MassPropertiesTest, CylinderClosedForm) {
  const double r = 0.05, h = 0.1, rho = 1000.0;
  const Part cyl = Primitive(Shape::kCylinder, {r, h, 0});
  const MassProperties mp = ShapeMassProperties(cyl, rho, "cylinder");
  const double L = 2 * h;
  const double m = rho * kPi * r * r * L;
  EXPECT_NEAR(mp.mass_kg, m, 1e-12);
  ExpectVectorNear(mp.com_m, Eigen::Vector3d::Zero(), 1e-15);
  const double ixx = m * (3 * r * r + L * L) / 12, izz = m * r * r / 2;
  ExpectMatrixNear(mp.inertia_kgm2, Eigen::Vector3d(ixx, ixx, izz).asDiagonal(), 1e-12);
}

TEST(MassPropertiesTest, SphereClosedForm) {
  const double r = 0.1, rho = 1000.0;
  const MassProperties mp = ShapeMassProperties(Primitive(Shape::kSphere, {r, 0, 0}), rho, "s");
  const double m = rho * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(mp.mass_kg, m, 1e-12);
  ExpectVectorNear(mp.com_m, Eigen::Vector3d::Zero(), 1e-15);
  ExpectMatrixNear(mp.inertia_kgm2, Eigen::Matrix3d::Identity() * (0.4 * m * r * r), 1e-12);
}

TEST(MassPropertiesTest, CapsuleClosedFormWithHemisphereOffset) {
  const double r = 0.03, h = 0.05, rho = 800.0;
  const Part cap = Primitive(Shape::kCapsule, {r, h, 0});
  const MassProperties mp = ShapeMassProperties(cap, rho, "capsule");
  // Cylinder of length 2h plus two hemispheres whose centres of mass lie 3r/8 beyond the
  // cylinder's end faces; a hemisphere's transverse inertia about its own CoM is 83/320 m r².
  const double mc = rho * kPi * r * r * 2 * h;
  const double mh = rho * 2.0 / 3.0 * kPi * r * r * r;
  const double d = h + 3.0 * r / 8.0;
  const double ixx =
      mc * (3 * r * r + 4 * h * h) / 12 + 2 * (83.0 / 320.0 * mh * r * r + mh * d * d);
  const double izz = mc * r * r / 2 + 2 * (0.4 * mh * r * r);
  EXPECT_NEAR(mp.mass_kg, mc + 2 * mh, 1e-12);
  EXPECT_NEAR(PartVolume(cap, "capsule") * rho, mc + 2 * mh, 1e-12);
  ExpectVectorNear(mp.com_m, Eigen::Vector3d::Zero(), 1e-15);
  ExpectMatrixNear(mp.inertia_kgm2, Eigen::Vector3d(ixx, ixx, izz).asDiagonal(), 1e-12);
}

TEST(MassPropertiesTest, ShortCapsuleTendsToSphere) {
  const double r = 0.04;
  const MassProperties cap =
      ShapeMassProperties(Primitive(Shape::kCapsule, {r, 1e-9, 0}), 1e3, "c");
  const MassProperties sph = ShapeMassProperties(Primitive(Shape::kSphere, {r, 0, 0}), 1e3, "s");
  EXPECT_NEAR(cap.mass_kg, sph.mass_kg, 1e-6);
  ExpectMatrixNear(cap.inertia_kgm2, sph.inertia_kgm2, 1e-9);
}

TEST(MassPropertiesTest, ClosedCubeMeshEqualsBox) {
  const Eigen::Vector3d h(0.1, 0.2, 0.3), c(1.0, -2.0, 3.0);
  const MassProperties mesh = MeshMassProperties(BoxMesh(h, c), 500.0, "cube");
  const MassProperties box = ShapeMassProperties(Primitive(Shape::kBox, h), 500.0, "box");
  EXPECT_NEAR(mesh.mass_kg, box.mass_kg, 1e-12);
  ExpectVectorNear(mesh.com_m, c, 1e-12);
  ExpectMatrixNear(mesh.inertia_kgm2, box.inertia_kgm2, 1e-12);
}

TEST(MassPropertiesTest, TetrahedronClosedForm) {
  // Corner tetrahedron (0, a e_x, b e_y, c e_z): V = abc/6, CoM (a, b, c)/4,
  // ∫x² dm = m a²/10, ∫xy dm = m ab/20, so about the CoM
  // I_xx = 3m(b² + c²)/80 and I_xy = m ab/80.
  const double a = 0.3, b = 0.2, c = 0.5, rho = 1200.0;
  TriangleMesh tet;
  tet.vertices = {{0, 0, 0}, {a, 0, 0}, {0, b, 0}, {0, 0, c}};
  tet.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const MassProperties mp = MeshMassProperties(tet, rho, "tetrahedron");
  const double m = rho * a * b * c / 6;
  EXPECT_NEAR(mp.mass_kg, m, 1e-12);
  ExpectVectorNear(mp.com_m, Eigen::Vector3d(a, b, c) / 4, 1e-14);
  Eigen::Matrix3d I;
  I << 3 * m * (b * b + c * c) / 80, m * a * b / 80, m * a * c / 80,  //
      m * a * b / 80, 3 * m * (a * a + c * c) / 80, m * b * c / 80,   //
      m * a * c / 80, m * b * c / 80, 3 * m * (a * a + b * b) / 80;
  ExpectMatrixNear(mp.inertia_kgm2, I, 1e-12);
}

TEST(MassPropertiesTest, RotatedTranslatedPart) {
  // Box rotated by θ about z and moved: I_O = R I_P Rᵀ, so I_xy = cos θ sin θ (I_xx − I_yy).
  const double theta = kPi / 6;
  Part box = Primitive(Shape::kBox, {0.1, 0.05, 0.02});
  box.density_kgm3 = 1000.0;
  box.X_OP = Pose::Identity();
  box.X_OP.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.X_OP.translation() = Eigen::Vector3d(0.3, -0.1, 0.2);
  ObjectModel object;
  object.name = "rotated";
  object.parts = {box};
  ComputeMassProperties(object, std::nullopt);
  const double m = 1000.0 * 0.2 * 0.1 * 0.04;
  const double ixx = m * (0.01 + 0.0016) / 12, iyy = m * (0.04 + 0.0016) / 12,
               izz = m * (0.04 + 0.01) / 12;
  const double cs = std::cos(theta), sn = std::sin(theta);
  Eigen::Matrix3d I;
  I << cs * cs * ixx + sn * sn * iyy, cs * sn * (ixx - iyy), 0,  //
      cs * sn * (ixx - iyy), sn * sn * ixx + cs * cs * iyy, 0,   //
      0, 0, izz;
  EXPECT_NEAR(object.props_O.mass_kg, m, 1e-12);
  ExpectVectorNear(object.props_O.com_m, Eigen::Vector3d(0.3, -0.1, 0.2), 1e-15);
  ExpectMatrixNear(object.props_O.inertia_kgm2, I, 1e-12);
  ExpectMatrixNear(object.parts[0].props_O.inertia_kgm2, I, 1e-12);
}

TEST(MassPropertiesTest, TwoPartCompositeParallelAxis) {
  // Box (turned 90° about z) at (0.3, 0, 0) and a sphere at the origin.
  Part box = Primitive(Shape::kBox, {0.1, 0.05, 0.02});
  box.density_kgm3 = 1000.0;
  box.X_OP.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.X_OP.translation() = Eigen::Vector3d(0.3, 0, 0);
  Part sphere = Primitive(Shape::kSphere, {0.05, 0, 0});
  sphere.mass_kg = 0.5;
  ObjectModel object;
  object.name = "composite";
  object.parts = {box, sphere};
  ComputeMassProperties(object, std::nullopt);

  const double mb = 1000.0 * 0.2 * 0.1 * 0.04, ms = 0.5, M = mb + ms;
  const double cx = mb * 0.3 / M;
  // The box's long side now lies along y: its own I_xx and I_yy swap.
  const double bxx = mb * (0.04 + 0.0016) / 12, byy = mb * (0.01 + 0.0016) / 12,
               bzz = mb * (0.04 + 0.01) / 12;
  const double is = 0.4 * ms * 0.05 * 0.05;
  const double dxb = 0.3 - cx, dxs = cx;
  const Eigen::Matrix3d I = Eigen::Vector3d(bxx + is, byy + is + mb * dxb * dxb + ms * dxs * dxs,
                                            bzz + is + mb * dxb * dxb + ms * dxs * dxs)
                                .asDiagonal();
  EXPECT_NEAR(object.props_O.mass_kg, M, 1e-12);
  EXPECT_NEAR(object.parts[1].props_O.mass_kg, 0.5, 1e-12);
  ExpectVectorNear(object.props_O.com_m, Eigen::Vector3d(cx, 0, 0), 1e-14);
  ExpectMatrixNear(object.props_O.inertia_kgm2, I, 1e-12);

  // A given total mass scales every part and keeps the CoM.
  ComputeMassProperties(object, 2.0);
  EXPECT_NEAR(object.props_O.mass_kg, 2.0, 1e-12);
  EXPECT_NEAR(object.parts[0].props_O.mass_kg + object.parts[1].props_O.mass_kg, 2.0, 1e-12);
  EXPECT_NEAR(object.parts[1].props_O.mass_kg / object.parts[0].props_O.mass_kg, ms / mb, 1e-12);
  ExpectVectorNear(object.props_O.com_m, Eigen::Vector3d(cx, 0, 0), 1e-14);
  ExpectMatrixNear(object.props_O.inertia_kgm2, I * (2.0 / M), 1e-12);
}

TEST(MassPropertiesTest, CombinedOfOneIsItself) {
  MassProperties a;
  a.mass_kg = 2;
  a.com_m = {1, 2, 3};
  a.inertia_kgm2 = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const MassProperties c = Combined({a});
  EXPECT_EQ(c.mass_kg, 2);
  ExpectVectorNear(c.com_m, a.com_m, 1e-15);
  ExpectMatrixNear(c.inertia_kgm2, a.inertia_kgm2, 1e-15);
}

TEST(MassPropertiesTest, InsideOutMeshIsAcceptedWithPositiveVolume) {
  const Eigen::Vector3d h(0.1, 0.2, 0.3), c(0.5, 0, 0);
  TriangleMesh inside_out = BoxMesh(h, c);
  for (Eigen::Vector3i& f : inside_out.faces) std::swap(f[1], f[2]);
  const MassProperties flipped = MeshMassProperties(inside_out, 500.0, "inside_out");
  const MassProperties normal = MeshMassProperties(BoxMesh(h, c), 500.0, "cube");
  EXPECT_GT(flipped.mass_kg, 0);
  EXPECT_NEAR(flipped.mass_kg, normal.mass_kg, 1e-12);
  ExpectVectorNear(flipped.com_m, c, 1e-12);
  ExpectMatrixNear(flipped.inertia_kgm2, normal.inertia_kgm2, 1e-12);

  Part part;
  part.shape = Shape::kMesh;
  part.mesh = inside_out;
  part.density_kgm3 = 500.0;
  EXPECT_NEAR(PartVolume(part, "inside_out"), 0.048, 1e-14);
  ObjectModel object;
  object.name = "inside_out";
  object.parts = {part};
  ComputeMassProperties(object, std::nullopt);
  EXPECT_NEAR(object.props_O.mass_kg, normal.mass_kg, 1e-12);
  // The stored mesh is turned outward.
  EXPECT_EQ(object.parts[0].mesh.faces[0], BoxMesh(h, c).faces[0]);
}

TEST(MassPropertiesTest, EmptyMeshIsRejected) {
  const std::string msg = ThrownMessage(TriangleMesh{}, "empty_input.obj");
  EXPECT_NE(msg.find("empty_input.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
}

TEST(MassPropertiesTest, OpenMeshIsRejected) {
  TriangleMesh open = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  open.faces.pop_back();
  const std::string msg = ThrownMessage(open, "open_input.stl");
  EXPECT_NE(msg.find("open_input.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("open mesh"), std::string::npos) << msg;
}

TEST(MassPropertiesTest, DegenerateTriangleIsRejected) {
  TriangleMesh mesh = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  mesh.vertices.push_back(0.5 * (mesh.vertices[0] + mesh.vertices[1]));  // on edge 0–1
  mesh.faces.emplace_back(0, 8, 1);
  const std::string msg = ThrownMessage(mesh, "degenerate_input");
  EXPECT_NE(msg.find("degenerate_input: faces[12]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("zero-area"), std::string::npos) << msg;

  TriangleMesh repeated = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  repeated.faces[3] = Eigen::Vector3i(2, 2, 5);
  EXPECT_NE(ThrownMessage(repeated, "r").find("zero-area"), std::string::npos);
}

TEST(MassPropertiesTest, NonManifoldAndMisorientedMeshesAreRejected) {
  TriangleMesh dup = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  dup.faces.push_back(dup.faces[0]);
  EXPECT_NE(ThrownMessage(dup, "dup").find("non-manifold"), std::string::npos);

  TriangleMesh one_flipped = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  std::swap(one_flipped.faces[0][1], one_flipped.faces[0][2]);
  EXPECT_NE(ThrownMessage(one_flipped, "flip").find("inconsistently oriented"), std::string::npos);

  TriangleMesh out_of_range = BoxMesh({0.1, 0.1, 0.1}, {0, 0, 0});
  out_of_range.faces[2][1] = 8;
  const std::string msg = ThrownMessage(out_of_range, "range");
  EXPECT_NE(msg.find("range: faces[2]: vertex index 8 out of range (8 vertices)"),
            std::string::npos)
      << msg;
}

TEST(MassPropertiesTest, ZeroVolumeMeshIsRejected) {
  TriangleMesh sheet;  // two triangles back to back: closed but flat
  sheet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  sheet.faces = {{0, 1, 2}, {0, 2, 1}};
  const std::string msg = ThrownMessage(sheet, "flat_input");
  EXPECT_NE(msg.find("flat_input"), std::string::npos) << msg;
  EXPECT_NE(msg.find("zero volume"), std::string::npos) << msg;
}

TEST(MassPropertiesTest, BadPrimitiveSizeAndDensityAreRejected) {
  EXPECT_THROW(ShapeMassProperties(Primitive(Shape::kBox, {0.1, 0, 0.1}), 1000, "b"), InputError);
  EXPECT_THROW(ShapeMassProperties(Primitive(Shape::kSphere, {-1, 0, 0}), 1000, "s"), InputError);
  EXPECT_THROW(ShapeMassProperties(Primitive(Shape::kBox, {0.1, 0.1, 0.1}), -3, "b"), InputError);
  Part both = Primitive(Shape::kBox, {0.1, 0.1, 0.1});
  both.density_kgm3 = 1;
  both.mass_kg = 1;
  ObjectModel object;
  object.name = "both";
  object.parts = {both};
  EXPECT_THROW(ComputeMassProperties(object, std::nullopt), InputError);
}

// Regression (experiments/fuzz): sizes and densities that are each finite but overflow or
// underflow the mass properties gave an object of infinite mass, NaN inertia or zero mass.
TEST(MassPropertiesTest, OutOfRangeMassPropertiesAreRejectedNamingThePart) {
  struct Case {
    Eigen::Vector3d size;
    double density;
    const char* mass;
  };
  const Case cases[] = {{{1, 1, 1}, 1e308, "mass inf kg"},
                        {{1e300, 1, 1}, 1.0, "mass 8e+300 kg"},
                        {{1e-120, 1e-120, 1e-120}, 1e-300, "mass 0 kg"}};
  for (const Case& c : cases) {
    Part box = Primitive(Shape::kBox, c.size);
    box.density_kgm3 = c.density;
    ObjectModel object;
    object.source = "o.json";
    object.parts = {box};
    try {
      ComputeMassProperties(object, std::nullopt);
      ADD_FAILURE() << c.mass;
    } catch (const InputError& e) {
      const std::string expect =
          "o.json: parts[0] (box): mass properties out of range (" + std::string(c.mass);
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
  // Two parts each in range whose sum overflows.
  Part heavy = Primitive(Shape::kBox, {1, 1, 1});
  heavy.mass_kg = 1.5e308;
  ObjectModel two;
  two.source = "two.json";
  two.parts = {heavy, heavy};
  two.parts[1].X_OP.translation().x() = 3;
  try {
    ComputeMassProperties(two, std::nullopt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("two.json: parts: mass properties out of range"),
              std::string::npos)
        << e.what();
  }
}

// Rotations used to check the lowest point: a few generic ones and the axis-aligned ones.
std::vector<Eigen::Matrix3d> TestRotations() {
  std::vector<Eigen::Matrix3d> rs = {Eigen::Matrix3d::Identity()};
  const Eigen::Vector3d axes[] = {{1, 0, 0}, {0, 1, 0}, {1, 2, 3}, {-2, 1, 0.5}, {0.3, -0.4, 1}};
  for (const Eigen::Vector3d& a : axes)
    for (double angle : {0.3, kPi / 2, 2.0, kPi})
      rs.push_back(Eigen::AngleAxisd(angle, a.normalized()).toRotationMatrix());
  return rs;
}

// Lowest z of points sampled densely on the part's surface features (corners, rims, poles).
double SampledLowestZ(const Part& part, const Pose& X_WP) {
  const Eigen::Vector3d s = part.size_m;
  double low = 1e300;
  auto take = [&](const Eigen::Vector3d& p_P) { low = std::min(low, (X_WP * p_P).z()); };
  const int n = 20000;
  switch (part.shape) {
    case Shape::kBox:
      for (int i = 0; i < 8; ++i)
        take({(i & 1) ? s.x() : -s.x(), (i & 2) ? s.y() : -s.y(), (i & 4) ? s.z() : -s.z()});
      break;
    case Shape::kCylinder:
      for (int i = 0; i < n; ++i) {
        const double phi = 2 * kPi * i / n;
        for (double z : {-s.y(), s.y()}) take({s.x() * std::cos(phi), s.x() * std::sin(phi), z});
      }
      break;
    case Shape::kCapsule:
    case Shape::kSphere: {
      const double h = part.shape == Shape::kCapsule ? s.y() : 0.0;
      for (int i = 0; i <= 200; ++i)
        for (int j = 0; j < 400; ++j) {
          const double th = kPi * i / 200, phi = 2 * kPi * j / 400;
          const Eigen::Vector3d d(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi),
                                  std::cos(th));
          for (double z : {-h, h}) take(Eigen::Vector3d(0, 0, z) + s.x() * d);
        }
      break;
    }
    case Shape::kMesh:
      for (const auto& v : part.mesh.vertices) take(v);
      break;
  }
  return low;
}

TEST(MassPropertiesTest, LowestPointIsExactForEveryShapeAndRotation) {
  std::vector<Part> parts = {
      Primitive(Shape::kBox, {0.1, 0.05, 0.02}), Primitive(Shape::kCylinder, {0.03, 0.08, 0}),
      Primitive(Shape::kCapsule, {0.02, 0.05, 0}), Primitive(Shape::kSphere, {0.04, 0, 0})};
  Part mesh;
  mesh.shape = Shape::kMesh;
  mesh.mesh = BoxMesh({0.03, 0.02, 0.01}, {0.01, 0, 0});
  parts.push_back(mesh);
  for (Part& part : parts) {
    part.X_OP.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
    part.X_OP.linear() =
        Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    for (const Eigen::Matrix3d& R : TestRotations()) {
      Pose X_WO = Pose::Identity();
      X_WO.linear() = R;
      X_WO.translation() = Eigen::Vector3d(0, 0, 1);
      ObjectModel object;
      object.parts = {part};
      const double exact = LowestPointZ(object, X_WO);
      const double sampled = SampledLowestZ(part, X_WO * part.X_OP);
      // Sampling never goes below the exact minimum and comes within the sampling error.
      EXPECT_LE(exact, sampled + 1e-12) << ShapeName(part.shape);
      EXPECT_NEAR(exact, sampled, 1e-5) << ShapeName(part.shape);
    }
  }
}

TEST(MassPropertiesTest, DefaultRestingPoseTouchesTheTable) {
  ObjectModel object;
  Part a = Primitive(Shape::kCylinder, {0.03, 0.08, 0});
  a.X_OP.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  a.X_OP.translation() = Eigen::Vector3d(0, 0, 0.5);
  Part b = Primitive(Shape::kSphere, {0.04, 0, 0});
  b.X_OP.translation() = Eigen::Vector3d(0.2, 0, 0.45);
  object.parts = {a, b};
  const Pose X_WO = DefaultRestingPose(object);
  EXPECT_TRUE(X_WO.linear().isIdentity(0));
  EXPECT_EQ(X_WO.translation().x(), 0);
  EXPECT_EQ(X_WO.translation().y(), 0);
  EXPECT_NEAR(LowestPointZ(object, X_WO), 0.0, 1e-15);
  // The sphere is lowest: 0.45 − 0.04 against the tilted cylinder's
  // 0.5 − 0.08 cos 0.7 − 0.03 sin 0.7.
  EXPECT_NEAR(X_WO.translation().z(), -(0.45 - 0.04), 1e-15);
}

}  // namespace
}  // namespace graspscore

#include "mjcf/gripper_urdf.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/object_io.h"
#include "mjcf/internal/mjcf_text.h"
#include "mjcf/internal/urdf_parse.h"

namespace graspscore {
namespace {

constexpr double kPadTouch_m = 1e-3;       // the pads' inner faces touch at zero travel within this
constexpr double kBoxPadDepth_m = 0.002;   // half thickness of the box and grid pad models
constexpr double kDomeApexRadius_m = 0.12;  // the dome's curvature radius across its shorter side
constexpr double kDomeDepthMin_m = 0.0005, kDomeDepthMax_m = 0.0015;

// One collision element in the palm frame P at zero finger travel: a box, cylinder or sphere
// with MJCF sizes (box half extents; cylinder radius and half length; sphere radius).
struct Element {
  std::string name;
  std::string type;  // "box", "cylinder", "sphere"
  Pose X_PE = Pose::Identity();
  Eigen::Vector3d size{0, 0, 0};
};

struct AlignedBox {
  Eigen::Vector3d lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  void Add(const Eigen::Vector3d& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
  void Add(const AlignedBox& b) { Add(b.lo), Add(b.hi); }
  Eigen::Vector3d Centre() const { return 0.5 * (lo + hi); }
  Eigen::Vector3d Half() const { return 0.5 * (hi - lo); }
};

Eigen::Vector3d LocalHalfExtents(const Element& e) {
  if (e.type == "box") return e.size;
  if (e.type == "cylinder") return {e.size[0], e.size[0], e.size[1]};
  return Eigen::Vector3d::Constant(e.size[0]);
}

// The element's bounding box, axis-aligned in the frame A (X_AP maps the palm frame to A).
AlignedBox BoundsIn(const Pose& X_AP, const Element& e) {
  const Eigen::Vector3d h = LocalHalfExtents(e);
  AlignedBox b;
  for (int k = 0; k < 8; ++k)
    b.Add(X_AP * e.X_PE * Eigen::Vector3d((k & 1 ? 1 : -1) * h.x(), (k & 2 ? 1 : -1) * h.y(), (k & 4 ? 1 : -1) * h.z()));
  return b;
}

AlignedBox BoundsIn(const Pose& X_AP, const std::vector<Element>& es) {
  AlignedBox b;
  for (const Element& e : es) b.Add(BoundsIn(X_AP, e));
  return b;
}

// A mesh collision element by its bounding box, in the frame of its <origin>.
Element MeshBounds(const urdf::Mesh& mesh, const std::filesystem::path& dir, const std::string& where) {
  const std::filesystem::path file = ResolveUrdfMesh(mesh.filename, dir);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    ThrowInput(where, "geometry.mesh.filename", "no such mesh file: " + file.string() + " (from \"" + mesh.filename + "\")");
  const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  if (!(scale.array() > 0).all()) ThrowInput(where, "geometry.mesh.scale", "must be > 0 on every axis");
  AlignedBox b;
  for (const TriangleMesh& m : ReadMeshFile(file.string()))
    for (const Eigen::Vector3d& v : m.vertices) b.Add(v.cwiseProduct(scale));
  if (!((b.hi - b.lo).array() > 0).all()) ThrowInput(where, "geometry.mesh", "encloses no volume: " + file.string());
  Element e;
  e.type = "box";
  e.size = b.Half();
  e.X_PE.translation() = b.Centre();
  return e;
}

Element ElementOf(const urdf::Collision& c, const std::filesystem::path& dir, const std::string& where) {
  if (!c.geometry) ThrowInput(where, "geometry", "missing");
  Element e;
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      e.type = "box", e.size = 0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& y = static_cast<const urdf::Cylinder&>(*c.geometry);
      e.type = "cylinder", e.size = Eigen::Vector3d(y.radius, 0.5 * y.length, 0);
      break;
    }
    case urdf::Geometry::SPHERE:
      e.type = "sphere", e.size = Eigen::Vector3d(static_cast<const urdf::Sphere&>(*c.geometry).radius, 0, 0);
      break;
    case urdf::Geometry::MESH:
      e = MeshBounds(static_cast<const urdf::Mesh&>(*c.geometry), dir, where);
      break;
  }
  const int n = e.type == "box" ? 3 : e.type == "cylinder" ? 2 : 1;
  for (int k = 0; k < n; ++k)
    if (!(e.size[k] > 0 && std::isfinite(e.size[k])))
      ThrowInput(where, "geometry", "its size must be > 0 and finite, got " + FormatNumber(2 * e.size[k]) + " m");
  e.X_PE = UrdfPose(c.origin) * e.X_PE;
  return e;
}

// The collision elements of a link and of the links fixed to it, in the frame P (X_PL: the
// link in P).
void Collect(const urdf::ModelInterface& model, const urdf::Link& link, const Pose& X_PL,
             const std::filesystem::path& dir, const std::string& path, std::vector<Element>& out) {
  for (size_t c = 0; c < link.collision_array.size(); ++c) {
    const urdf::Collision& col = *link.collision_array[c];
    const std::string where = path + ": link '" + link.name + "' collision[" + std::to_string(c) + "]";
    Element e = ElementOf(col, dir, where);
    e.name = link.name + "_" + (col.name.empty() ? std::to_string(c) : col.name);
    e.X_PE = X_PL * e.X_PE;
    out.push_back(std::move(e));
  }
  for (const urdf::JointSharedPtr& j : link.child_joints)
    if (j->type == urdf::Joint::FIXED)
      if (const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name))
        Collect(model, *child, X_PL * UrdfPose(j->parent_to_joint_origin_transform), dir, path, out);
}

struct Finger {
  const urdf::Joint* joint = nullptr;
  const urdf::Link* link = nullptr;
  Pose X_PF = Pose::Identity();     // the finger link in P at zero travel
  Eigen::Vector3d axis_P{0, 0, 0};  // its opening direction in P
  std::vector<Element> elements;    // in P
  size_t pad = 0;                   // the element that is its pad
};

Finger FingerOf(const urdf::ModelInterface& model, const urdf::Joint& j, const std::filesystem::path& dir,
                const std::string& path) {
  const std::string where = path + ": joint '" + j.name + "'";
  Finger f;
  f.joint = &j;
  f.link = model.getLink(j.child_link_name).get();
  if (f.link == nullptr) ThrowInput(where, "child", "names no link: '" + j.child_link_name + "'");
  if (!j.limits) ThrowInput(where, "limit", "missing (the finger's travel and effort)");
  if (std::abs(j.limits->lower) > 1e-9)
    ThrowInput(where, "limit.lower", "must be 0 (closed at zero travel), got " + FormatNumber(j.limits->lower));
  if (!(j.limits->upper > 0)) ThrowInput(where, "limit.upper", "must be > 0 m, got " + FormatNumber(j.limits->upper));
  if (!(j.limits->effort > 0)) ThrowInput(where, "limit.effort", "must be > 0 N, got " + FormatNumber(j.limits->effort));
  f.X_PF = UrdfPose(j.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  if (!(axis.norm() > 1e-9)) ThrowInput(where, "axis", "must not be zero");
  f.axis_P = f.X_PF.linear() * axis.normalized();
  Collect(model, *f.link, f.X_PF, dir, path, f.elements);
  if (f.elements.empty())
    ThrowInput(path + ": link '" + f.link->name + "'", "collision", "missing (the finger needs its pad's geometry)");
  return f;
}

// The pad: the element reaching nearest the closing plane (lowest along the finger's own
// opening direction).
size_t PadOf(const Finger& f) {
  size_t best = 0;
  double best_reach = 1e9;
  Pose X_AP = Pose::Identity();  // the finger's opening direction as y
  X_AP.linear() = Eigen::Quaterniond::FromTwoVectors(f.axis_P, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (size_t i = 0; i < f.elements.size(); ++i) {
    const double reach = BoundsIn(X_AP, f.elements[i]).lo.y();
    if (reach < best_reach - 1e-9) best = i, best_reach = reach;
  }
  return best;
}

// The palm's two prismatic finger joints.
std::vector<Finger> FingersOf(const urdf::ModelInterface& model, const urdf::Link& palm,
                              const std::filesystem::path& dir, const std::string& path) {
  std::vector<Finger> fingers;
  std::string names;
  for (const urdf::JointSharedPtr& j : palm.child_joints)
    if (j->type == urdf::Joint::PRISMATIC) {
      fingers.push_back(FingerOf(model, *j, dir, path));
      names += (names.empty() ? "" : ", ") + j->name;
    }
  if (fingers.size() != 2)
    ThrowInput(path + ": link '" + palm.name + "'", "joints",
               "a parallel gripper needs two prismatic finger joints on its palm, found " +
                   std::to_string(fingers.size()) + (names.empty() ? "" : " (" + names + ")"));
  const std::string both = "joints '" + fingers[0].joint->name + "' and '" + fingers[1].joint->name + "'";
  if (fingers[0].axis_P.dot(fingers[1].axis_P) > -0.999)
    ThrowInput(path + ": " + both, "axis", "the fingers must move in opposite directions along one axis");
  if (std::abs(fingers[0].joint->limits->upper - fingers[1].joint->limits->upper) > 1e-6)
    ThrowInput(path + ": " + both, "limit.upper",
               "the coupled fingers must travel equally, got " + FormatNumber(fingers[0].joint->limits->upper) +
                   " and " + FormatNumber(fingers[1].joint->limits->upper) + " m");
  for (Finger& f : fingers) f.pad = PadOf(f);
  return fingers;
}

// G in the palm frame: +y the first finger's axis, +x the approach, origin between the pads.
Pose FrameOf(const std::vector<Finger>& fingers, const GripperUrdfOptions& options, const std::string& path) {
  const Eigen::Vector3d y = fingers[0].axis_P;
  const Element& pad_plus = fingers[0].elements[fingers[0].pad];
  const Element& pad_minus = fingers[1].elements[fingers[1].pad];
  Eigen::Vector3d x;
  if (options.approach_axis) {
    x = *options.approach_axis;
    if (!(x.norm() > 1e-9) || !x.allFinite()) ThrowInput(path, "approach axis", "must be a non-zero vector");
    x.normalize();
    if (std::abs(x.dot(y)) > 1e-3)
      ThrowInput(path, "approach axis", "must be perpendicular to the fingers' axis (" + FormatNumber(y.x()) + ", " +
                                            FormatNumber(y.y()) + ", " + FormatNumber(y.z()) + ")");
  } else {
    const Eigen::Vector3d c = 0.5 * (pad_plus.X_PE.translation() + pad_minus.X_PE.translation());
    x = c - c.dot(y) * y;
    if (!(x.norm() > 1e-3))
      ThrowInput(path, "approach axis", "the pads lie at the palm's origin: give the approach axis");
    x.normalize();
  }
  Pose X_PG = Pose::Identity();
  X_PG.linear().col(0) = x;
  X_PG.linear().col(1) = (y - y.dot(x) * x).normalized();
  X_PG.linear().col(2) = x.cross(X_PG.linear().col(1));
  // The pads' inner faces in these axes: the +y pad's lowest y and the −y pad's highest.
  const AlignedBox plus = BoundsIn(X_PG.inverse(), pad_plus), minus = BoundsIn(X_PG.inverse(), pad_minus);
  const double gap = plus.lo.y() - minus.hi.y();
  if (std::abs(gap) > kPadTouch_m)
    ThrowInput(path, "pads", "the pads' inner faces must touch at zero travel (within 1 mm), they are " +
                                 FormatNumber(gap * 1000) + " mm apart (" + pad_plus.name + ", " + pad_minus.name + ")");
  const Eigen::Vector3d origin(0.5 * (plus.Centre().x() + minus.Centre().x()), 0.5 * (plus.lo.y() + minus.hi.y()),
                               0.5 * (plus.Centre().z() + minus.Centre().z()));
  X_PG.translation() = X_PG.linear() * origin;
  return X_PG;
}

std::string AxisText(const Eigen::Vector3d& v) {
  return "(" + FormatNumber(std::round(v.x() * 1e4) / 1e4 + 0.0) + ", " + FormatNumber(std::round(v.y() * 1e4) / 1e4 + 0.0) +
         ", " + FormatNumber(std::round(v.z() * 1e4) / 1e4 + 0.0) + ")";
}

GripperBox BoxOf(const std::string& name, const AlignedBox& b) {
  GripperBox g;
  g.name = name;
  g.X_GB.translation() = b.Centre();
  g.half_extents_m = b.Half();
  return g;
}

// ---- MJCF text ----

std::string PosQuat(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d& p = X.translation();
  return "pos=\"" + Nums({p.x(), p.y(), p.z()}) + "\" quat=\"" + Nums({q.w(), q.x(), q.y(), q.z()}) + "\"";
}

// <inertial> of a link's stated mass properties, in G (X_GL: the link in G).
std::string InertialXml(const urdf::Link& link, const Pose& X_GL, const std::string& path) {
  const std::string where = path + ": link '" + link.name + "'";
  if (!link.inertial) ThrowInput(where, "inertial", "missing (the simulated gripper needs its masses)");
  const GivenMassProperties g = GivenOf(*link.inertial, where);
  CheckInertia(g.props_O.inertia_kgm2, where, "inertial.inertia");
  const Eigen::Vector3d c = X_GL * g.props_O.com_m;
  const Eigen::Matrix3d I = X_GL.linear() * g.props_O.inertia_kgm2 * X_GL.linear().transpose();
  return "<inertial pos=\"" + Nums({c.x(), c.y(), c.z()}) + "\" mass=\"" + Num(g.props_O.mass_kg) +
         "\" fullinertia=\"" + Nums({I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}) + "\"/>";
}

// A box as a convex mesh of its 8 corners (a mesh pair makes one contact: the Fetch's finger
// shells).
std::string ShellMesh(const std::string& name, const AlignedBox& b) {
  std::string v;
  for (int k = 0; k < 8; ++k)
    v += (k ? "  " : "") + Nums({k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(), k & 4 ? b.hi.z() : b.lo.z()});
  return "    <mesh name=\"" + name + "\" vertex=\"" + v + "\"/>\n";
}

struct PadSize {
  double length, height, centre_x, centre_z;
};

double DomeDepth(const PadSize& p) {
  const double c = 0.5 * std::min(p.length, p.height);
  return std::clamp(c * c / kDomeApexRadius_m, kDomeDepthMin_m, kDomeDepthMax_m);
}

// The pad files of one side (sign +1: the +y finger), one per pad model.
void PadFiles(const PadSize& p, int sign, std::map<std::string, std::string>& files) {
  const std::string side = sign > 0 ? "plus" : "minus";
  const std::string head = "<!-- Pad models of the " + std::string(sign > 0 ? "+y" : "-y") +
                           " finger of an imported gripper (mjcf/gripper_urdf.cc; mjcf/README.md) -->\n<mujoco>\n";
  const double b = DomeDepth(p);
  files["pad_dome_" + side + ".xml"] = head + "  <geom name=\"pad_" + side + "_dome\" class=\"pad\" type=\"ellipsoid\" size=\"" +
                                       Nums({0.5 * p.length, b, 0.5 * p.height}) + "\" pos=\"" +
                                       Nums({p.centre_x, sign * b, p.centre_z}) + "\"/>\n</mujoco>\n";
  files["pad_box_" + side + ".xml"] = head + "  <geom name=\"pad_" + side + "_box\" class=\"pad\" size=\"" +
                                      Nums({0.5 * p.length, kBoxPadDepth_m, 0.5 * p.height}) + "\" pos=\"" +
                                      Nums({p.centre_x, sign * kBoxPadDepth_m, p.centre_z}) + "\"/>\n</mujoco>\n";
  std::string grid = head;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) {
      const int cell = 3 * i + k;
      grid += "  <geom name=\"pad_" + side + "_grid" + (cell < 10 ? "0" : "") + std::to_string(cell) +
              "\" class=\"pad_cell\" size=\"" + Nums({p.length / 10, kBoxPadDepth_m, p.height / 6}) + "\" pos=\"" +
              Nums({p.centre_x + (i - 2) * p.length / 5, sign * kBoxPadDepth_m, p.centre_z + (k - 1) * p.height / 3}) + "\"/>\n";
    }
  files["pad_grid_" + side + ".xml"] = grid + "</mujoco>\n";
}

std::string GeomXml(const std::string& name, const Element& e, const Pose& X_GP) {
  const int n = e.type == "box" ? 3 : e.type == "cylinder" ? 2 : 1;
  std::string size;
  for (int k = 0; k < n; ++k) size += (k ? " " : "") + Num(e.size[k]);
  return "      <geom name=\"" + name + "\" class=\"gripper\" type=\"" + e.type + "\" size=\"" + size + "\" " +
         PosQuat(X_GP * e.X_PE) + "/>\n";
}

// One finger body: its elements as shells (the pad's cut back behind the pad surface), its
// pad included.
std::string FingerXml(const Finger& f, int sign, const Pose& X_GP, double recess, const std::string& path,
                      std::string& assets) {
  const std::string side = sign > 0 ? "plus" : "minus";
  std::string body = "      <body name=\"finger_" + side + "\">\n        <joint name=\"finger_" + side +
                     "\" type=\"slide\" axis=\"0 " + (sign > 0 ? "1" : "-1") + " 0\" limited=\"true\" range=\"0 " +
                     Num(f.joint->limits->upper) + "\" damping=\"30\"/>\n        " +
                     InertialXml(*f.link, X_GP * f.X_PF, path) + "\n";
  for (size_t i = 0; i < f.elements.size(); ++i) {
    const std::string name = "finger_" + side + "_" + SafeName(f.elements[i].name);
    if (f.elements[i].type != "box") {
      body += "  " + GeomXml(name, f.elements[i], X_GP).substr(2);
      continue;
    }
    AlignedBox b = BoundsIn(X_GP, f.elements[i]);
    if (i == f.pad) (sign > 0 ? b.lo.y() : b.hi.y()) = sign * recess;
    if (!(b.hi.y() > b.lo.y())) continue;  // a pad no thicker than the recess has no shell
    assets += ShellMesh(name, b);
    body += "        <geom name=\"" + name + "\" class=\"gripper\" type=\"mesh\" mesh=\"" + name + "\"/>\n";
  }
  return body + "        <include file=\"pad_dome_" + side + ".xml\"/>\n      </body>\n";
}

// The text between the first `open` and the matching `close` in xml (both included).
std::pair<size_t, size_t> Section(const std::string& xml, const std::string& open, const std::string& close) {
  const size_t a = xml.find(open);
  const size_t b = a == std::string::npos ? a : xml.find(close, a);
  if (b == std::string::npos) throw std::logic_error("fetch_gripper.xml lacks " + open + " … " + close);
  return {a, b + close.size()};
}

// fetch_gripper.xml with its assets and gripper body replaced: the simulation settings, the
// mocap, the weld, the coupling, the tendon and the actuator stay the Fetch's.
std::string GripperXml(const std::string& name, const std::string& assets, const std::string& body) {
  std::string xml = ReadTextFile((std::filesystem::path(DataDir()) / "mjcf" / "fetch_gripper.xml").string());
  xml.erase(0, xml.find("<mujoco"));
  const auto [a0, a1] = Section(xml, "<asset>", "</asset>");
  xml.replace(a0, a1 - a0, "<asset>\n" + assets + "  </asset>");
  const auto [b0, b1] = Section(xml, "<body name=\"gripper_link\"", "\n  </worldbody>");
  xml.replace(b0, b1 - b0, body + "\n  </worldbody>");
  const auto [m0, m1] = Section(xml, "<mujoco model=\"", ">");
  xml.replace(m0, m1 - m0, "<mujoco model=\"" + SafeName(name) + "_gripper\">");
  return "<!-- " + name + ": imported from a URDF by graspscore (mjcf/gripper_urdf.cc); the simulation settings are\n"
         "     fetch_gripper.xml's. G is gripper_link's frame. -->\n" + xml;
}

}  // namespace

GripperSpec ImportGripperUrdf(const std::string& path, const GripperUrdfOptions& options) {
  const urdf::ModelInterfaceSharedPtr model = ReadUrdfModel(path);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const urdf::LinkConstSharedPtr palm = options.palm_link.empty() ? model->getRoot() : model->getLink(options.palm_link);
  if (!palm) ThrowInput(path, "palm link", "no link named '" + options.palm_link + "'");
  std::vector<Element> palm_elements;
  Collect(*model, *palm, Pose::Identity(), dir, path, palm_elements);
  const std::vector<Finger> fingers = FingersOf(*model, *palm, dir, path);
  const Pose X_PG = FrameOf(fingers, options, path);
  const Pose X_GP = X_PG.inverse();

  GripperSpec spec = DefaultGripperSpec();
  spec.name = model->getName().empty() ? palm->name : model->getName();
  spec.tau_max_source = "the shipped Fetch's (mjcf/fetch_gripper.json), not calibrated for this gripper "
                        "(graspscore experiment calibration --gripper " + path + ")";
  spec.max_opening_m = 2 * fingers[0].joint->limits->upper;
  spec.grip_force_N = std::min(fingers[0].joint->limits->effort, fingers[1].joint->limits->effort);
  spec.grip_force_source = "the finger joints' effort limit in " + path;
  spec.frame.link = palm->name;
  spec.frame.X_LG = X_PG;
  spec.frame.note = "G +x (approach) = " + palm->name + " " + AxisText(X_PG.linear().col(0)) + ", +y (closing) = " +
                    AxisText(X_PG.linear().col(1)) + " (joint " + fingers[0].joint->name + "), +z = " +
                    AxisText(X_PG.linear().col(2)) + "; origin " + AxisText(X_PG.translation()) +
                    " m, between the pads' inner faces";

  spec.palm_boxes.clear();
  for (const Element& e : palm_elements) spec.palm_boxes.push_back(BoxOf(SafeName(e.name), BoundsIn(X_GP, e)));
  spec.finger_box = BoxOf("finger", BoundsIn(X_GP, fingers[0].elements));
  const AlignedBox pad = BoundsIn(X_GP, fingers[0].elements[fingers[0].pad]);
  spec.pad_length_m = 2 * pad.Half().x();
  spec.pad_height_m = 2 * pad.Half().z();
  spec.pad_center_x_m = pad.Centre().x();
  const PadSize pad_size{spec.pad_length_m, spec.pad_height_m, pad.Centre().x(), pad.Centre().z()};

  std::string assets, body = "<body name=\"gripper_link\" pos=\"0 0 0.5\">\n      <freejoint name=\"hand_free\"/>\n      " +
                                 InertialXml(*palm, X_GP, path) + "\n";
  for (const Element& e : palm_elements) body += GeomXml("palm_" + SafeName(e.name), e, X_GP);
  body += "      <site name=\"grasp_center\" size=\"0.003\" rgba=\"0.2 0.9 0.2 0.5\" group=\"4\"/>\n";
  const double recess = 2.0 / 3.0 * DomeDepth(pad_size);  // the shell behind the pad, in front of the dome's middle
  body += FingerXml(fingers[0], +1, X_GP, recess, path, assets);
  body += FingerXml(fingers[1], -1, X_GP, recess, path, assets);
  body += "    </body>";
  spec.mjcf = SafeName(spec.name) + "_gripper.xml";
  spec.mjcf_files = {{spec.mjcf, GripperXml(spec.name, assets, body)}};
  PadFiles(pad_size, +1, spec.mjcf_files);
  PadFiles(pad_size, -1, spec.mjcf_files);
  return spec;
}

std::vector<std::string> BuiltinGripperNames() { return {"fetch", "panda"}; }

namespace {

GripperUrdfOptions ImportOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  GripperUrdfOptions o;
  if (!j.is_object()) ThrowInput(where, "urdf_import", "expected a JSON object, got " + j.dump());
  o.palm_link = String(j, "palm_link", where + ": urdf_import", "");
  if (j.contains("approach_axis")) o.approach_axis = Vec3FromJson(j["approach_axis"], where, "urdf_import.approach_axis");
  return o;
}

// A spec file that names a URDF: the import, with the file's own fields in its place.
GripperSpec SpecOverUrdf(const nlohmann::json& j, const std::string& path) {
  const std::string where = path;
  const std::filesystem::path urdf = std::filesystem::path(path).parent_path() / RequiredString(j, "urdf", where);
  const GripperSpec imported =
      ImportGripperUrdf(urdf.string(), j.contains("urdf_import") ? ImportOptionsFromJson(j["urdf_import"], where)
                                                                 : GripperUrdfOptions{});
  nlohmann::json merged = GripperSpecToJson(imported);
  for (const auto& [key, value] : j.items())
    if (key != "urdf" && key != "urdf_import") merged[key] = value;
  GripperSpec spec = GripperSpecFromJson(merged, where);
  spec.mjcf = imported.mjcf;
  spec.mjcf_files = imported.mjcf_files;
  return spec;
}

}  // namespace

GripperSpec LoadGripper(const std::string& arg) {
  if (arg.empty() || arg == "fetch") return DefaultGripperSpec();
  if (arg == "panda") return LoadGripper((std::filesystem::path(DataDir()) / "mjcf" / "panda_gripper.json").string());
  const std::string ext = std::filesystem::path(arg).extension().string();
  if (ext == ".urdf" || ext == ".URDF") return ImportGripperUrdf(arg);
  const nlohmann::json j = ReadJsonFile(arg);
  if (j.is_object() && j.contains("urdf")) return SpecOverUrdf(j, arg);
  return ReadGripperSpec(arg);
}

std::string WriteGripperFiles(const GripperSpec& spec, const std::string& dir) {
  CreateOutputDir(dir);
  nlohmann::json j = GripperSpecToJson(spec);
  j["mjcf"] = std::filesystem::path(spec.mjcf).filename().string();
  const std::string path = (std::filesystem::path(dir) / (SafeName(spec.name) + "_gripper.json")).string();
  // All or none: a failure (a full disk, a file-size limit) leaves no MJCF file without its spec.
  const std::string spec_text = JsonFileText(j);
  std::vector<std::pair<std::string, std::string_view>> files;
  for (const auto& [name, text] : spec.mjcf_files) files.emplace_back((std::filesystem::path(dir) / name).string(), text);
  files.emplace_back(path, spec_text);
  WriteFilesAtomically(files);
  return path;
}

}  // namespace graspscore

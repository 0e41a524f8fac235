#include "analyzer/contact_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "analyzer/geometry.h"

namespace graspscore {
namespace {

// One ray of a finger's search: where it starts on the pad face, how deep the finger's
// frontmost surface lies behind the dome's apex there, and what it met.
struct PadRay {
  Eigen::Vector3d o_G;
  double depth_m = 0;
  ContactSurface surface = ContactSurface::kShell;
  RayHit hit;
  double gap_m = 0;  // from the finger's surface to the object along the closing direction
};

// Depth of the finger's frontmost surface behind the apex at pad coordinates (u, v) in half
// lengths and half heights from the dome's centre: the dome where it stands proud of the
// shell, else the shell.
std::pair<double, ContactSurface> SurfaceDepth(double u, double v) {
  const double q = u * u + v * v;
  if (q < 1) {
    const double d = kDomeDepth_m * (1 - std::sqrt(1 - q));
    if (d < kShellRecess_m) return {d, ContactSurface::kDome};
  }
  return {kShellRecess_m, ContactSurface::kShell};
}

// The rays of finger `side` that meet the object, with their gaps.
std::vector<PadRay> CastFinger(const ObjectModel& object, const GripperSpec& gripper, const Pose& X_OG,
                               double opening_m, double side, const std::vector<PartBound>* bounds,
                               const ContactSetSearch& s) {
  const Eigen::Vector3d d_G(0, -side, 0);
  const Eigen::Vector3d d_O = X_OG.linear() * d_G;
  std::vector<PadRay> rays;
  for (int i = 0; i < s.rays_along_x; ++i) {
    const double u = s.rays_along_x > 1 ? 2.0 * i / (s.rays_along_x - 1) - 1.0 : 0.0;
    for (int k = 0; k < s.rays_along_z; ++k) {
      const double v = s.rays_along_z > 1 ? 2.0 * k / (s.rays_along_z - 1) - 1.0 : 0.0;
      PadRay r;
      r.o_G = Eigen::Vector3d(gripper.pad_center_x_m + 0.5 * u * gripper.pad_length_m, side * 0.5 * opening_m,
                              0.5 * v * gripper.pad_height_m);
      std::tie(r.depth_m, r.surface) = SurfaceDepth(u, v);
      const auto hit = RayCast(object, X_OG * r.o_G, d_O, opening_m, bounds);
      if (!hit) continue;
      r.hit = *hit;
      r.gap_m = hit->t + r.depth_m;
      rays.push_back(r);
    }
  }
  return rays;
}

// Room for the dome contact's pressure to move along the pad (+x, −x, +z, −z): what the
// rotation criterion rolls it by on the dome's curvature, at most to the pad's edge.
void RollRoom(const GripperSpec& gripper, const Eigen::Vector3d& p_G, double criterion_rad, double* room) {
  const double a = 0.5 * gripper.pad_length_m, c = 0.5 * gripper.pad_height_m;
  const double roll_x = a * a / kDomeDepth_m * criterion_rad;  // curvature radius × angle
  const double roll_z = c * c / kDomeDepth_m * criterion_rad;
  const double x = p_G.x() - gripper.pad_center_x_m, z = p_G.z();
  room[0] = std::clamp(a - x, 0.0, roll_x);
  room[1] = std::clamp(a + x, 0.0, roll_x);
  room[2] = std::clamp(c - z, 0.0, roll_z);
  room[3] = std::clamp(c + z, 0.0, roll_z);
}

// The contacts of one finger: per (surface, part) within squeeze_m of the first touch, the
// deepest ray.
std::vector<FingerContact> FingerContacts(const std::vector<PadRay>& rays, const GripperSpec& gripper,
                                          const Pose& X_OG, int side, const ContactSetSearch& s) {
  double first = std::numeric_limits<double>::infinity();
  for (const PadRay& r : rays) first = std::min(first, r.gap_m);
  std::map<std::pair<int, int>, const PadRay*> deepest;
  for (const PadRay& r : rays) {
    if (r.gap_m > first + s.squeeze_m) continue;
    const auto key = std::make_pair(static_cast<int>(r.surface), r.hit.part);
    auto [it, inserted] = deepest.emplace(key, &r);
    if (!inserted && r.gap_m < it->second->gap_m) it->second = &r;
  }
  std::vector<FingerContact> out;
  const Eigen::Matrix3d R_GO = X_OG.linear().transpose();
  for (const auto& [key, r] : deepest) {
    FingerContact c;
    c.finger = side;
    c.surface = r->surface;
    c.part = r->hit.part;
    c.p_G = r->o_G + Eigen::Vector3d(0, -side * r->hit.t, 0);
    c.n_G = r->hit.started_inside ? Eigen::Vector3d(0, -side, 0) : Eigen::Vector3d(-(R_GO * r->hit.n_O).normalized());
    if (c.surface == ContactSurface::kDome) RollRoom(gripper, c.p_G, s.rotation_criterion_rad, c.roll_m);
    out.push_back(c);
  }
  return out;
}

}  // namespace

const char* ContactSurfaceName(ContactSurface s) { return s == ContactSurface::kDome ? "dome" : "shell"; }

ContactSet FindContactSet(const ObjectModel& object, const GripperSpec& gripper, const Pose& X_OG,
                          double opening_m, const std::vector<PartBound>* bounds,
                          const ContactSetSearch& search) {
  const double opening = opening_m > 0 ? opening_m : gripper.max_opening_m;
  ContactSet set;
  const auto plus = CastFinger(object, gripper, X_OG, opening, +1.0, bounds, search);
  const auto minus = CastFinger(object, gripper, X_OG, opening, -1.0, bounds, search);
  if (plus.empty() || minus.empty()) {
    set.why_not = plus.empty() && minus.empty() ? "neither finger meets the object"
                  : plus.empty()                ? "the +y finger meets no part of the object"
                                                : "the -y finger meets no part of the object";
    return set;
  }
  set.found = true;
  for (int side : {+1, -1})
    for (FingerContact& c : FingerContacts(side > 0 ? plus : minus, gripper, X_OG, side, search))
      set.contacts.push_back(c);
  return set;
}

}  // namespace graspscore

#include "analyzer/contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "analyzer/geometry.h"

namespace graspscore {
namespace {

// The first contact of one pad (side +1 is the +y pad, closing along −y; −1 the −y pad) and
// the share of the pad's rays that meet the object there.
struct PadTouch {
  Eigen::Vector3d p_G;
  double share = 0;
};
std::optional<PadTouch> FirstPadTouch(const ObjectModel& object, const GripperSpec& gripper,
                                   const Pose& X_OG, double opening_m, double side,
                                   const std::vector<PartBound>* bounds, const ContactSearch& s) {
  const Eigen::Vector3d d_O = X_OG.linear() * Eigen::Vector3d(0, -side, 0);
  struct Hit {
    double t;
    Eigen::Vector3d p_G;
  };
  std::vector<Hit> hits;
  double first = std::numeric_limits<double>::infinity();
  for (int i = 0; i < s.rays_along_x; ++i) {
    const double fx = s.rays_along_x > 1 ? static_cast<double>(i) / (s.rays_along_x - 1) - 0.5 : 0.0;
    for (int k = 0; k < s.rays_along_z; ++k) {
      const double fz = s.rays_along_z > 1 ? static_cast<double>(k) / (s.rays_along_z - 1) - 0.5 : 0.0;
      const Eigen::Vector3d o_G(gripper.pad_center_x_m + fx * gripper.pad_length_m,
                                side * 0.5 * opening_m, fz * gripper.pad_height_m);
      // The pad travels at most the whole opening (the other pad may push the object).
      const auto hit = RayCast(object, X_OG * o_G, d_O, opening_m, bounds);
      if (!hit) continue;
      hits.push_back({hit->t, o_G + Eigen::Vector3d(0, -side * hit->t, 0)});
      first = std::min(first, hit->t);
    }
  }
  if (hits.empty()) return std::nullopt;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const Hit& h : hits)
    if (h.t <= first + s.tie_m) {
      sum += h.p_G;
      ++n;
    }
  Eigen::Vector3d c = sum / n;
  c.y() = side * 0.5 * opening_m - side * first;  // the face where the pad stops
  return PadTouch{c, static_cast<double>(n) / (s.rays_along_x * s.rays_along_z)};
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// A polygon of positive area around a degenerate hull (a point or a segment), `r` wide.
std::vector<Eigen::Vector2d> Thicken(const std::vector<Eigen::Vector2d>& hull, double r) {
  const Eigen::Vector2d a = hull.front(), b = hull.back();
  Eigen::Vector2d t = b - a;
  t = t.norm() > 0 ? Eigen::Vector2d(t.normalized()) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d n(-t.y(), t.x());
  return {a - r * t - r * n, b + r * t - r * n, b + r * t + r * n, a - r * t + r * n};
}

}  // namespace

GraspContacts FindContacts(const ObjectModel& object, const GripperSpec& gripper, const Pose& X_OG,
                           double opening_m, const std::vector<PartBound>* bounds,
                           const ContactSearch& search) {
  const double opening = opening_m > 0 ? opening_m : gripper.max_opening_m;
  GraspContacts c;
  const auto plus = FirstPadTouch(object, gripper, X_OG, opening, +1.0, bounds, search);
  const auto minus = FirstPadTouch(object, gripper, X_OG, opening, -1.0, bounds, search);
  if (!plus || !minus) {
    c.why_not = !plus && !minus ? "neither pad meets the object"
                : !plus         ? "the +y pad meets no part of the object"
                                : "the -y pad meets no part of the object";
    return c;
  }
  c.found = true;
  c.plus_G = plus->p_G;
  c.minus_G = minus->p_G;
  c.patch_share = 0.5 * (plus->share + minus->share);
  c.pivot_G = 0.5 * (c.plus_G + c.minus_G);
  c.separation_m = std::max(0.0, c.plus_G.y() - c.minus_G.y());
  return c;
}

std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower hull
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

ClipPolygon::ClipPolygon(const std::vector<Eigen::Vector2d>& hull_in, double slack_m) {
  empty_ = hull_in.empty();
  std::vector<Eigen::Vector2d> thickened;
  if (!empty_ && hull_in.size() < 3) thickened = Thicken(hull_in, std::max(slack_m, 1e-12));
  const std::vector<Eigen::Vector2d>& hull = hull_in.size() < 3 ? thickened : hull_in;
  edges_.reserve(hull.size());
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len == 0) continue;
    edges_.push_back({a, Eigen::Vector2d(e.y() / len, -e.x() / len)});  // outward for counter-clockwise
  }
}

LineClip ClipPolygon::Clip(const Eigen::Vector2d& o, const Eigen::Vector2d& d) const {
  LineClip clip{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  if (empty_) return {1.0, 0.0};
  const double tolerance = 1e-12;  // edges of a polygon are exact; degenerate hulls were thickened
  for (const Edge& edge : edges_) {
    // Inside: n·(o + λd − a) ≤ slack.
    const double num = tolerance - edge.n.dot(o - edge.a), den = edge.n.dot(d);
    if (den == 0) {
      if (num < 0) return {1.0, 0.0};
    } else if (den > 0) {
      clip.hi = std::min(clip.hi, num / den);
    } else {
      clip.lo = std::max(clip.lo, num / den);
    }
  }
  return clip;
}

LineClip ClipLine(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& o,
                  const Eigen::Vector2d& d, double slack_m) {
  return ClipPolygon(hull, slack_m).Clip(o, d);
}

bool InConvexPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p, double slack_m) {
  const LineClip c = ClipLine(hull, p, Eigen::Vector2d(1, 0), slack_m);
  return !c.empty() && c.lo <= 0 && c.hi >= 0;
}

SupportRegion SupportOf(const ObjectModel& object, const Pose& X_WO, double tolerance_m) {
  constexpr int kRimPoints = 64;
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d down_W(0, 0, -1);
  for (const Part& part : object.parts) {
    const Pose X_WP = X_WO * part.X_OP;
    const Eigen::Vector3d& s = part.size_m;
    switch (part.shape) {
      case Shape::kMesh:
        for (const Eigen::Vector3d& v : part.mesh.vertices) pts.push_back(X_WP * v);
        break;
      case Shape::kBox:
        for (int i = 0; i < 8; ++i)
          pts.push_back(X_WP * Eigen::Vector3d((i & 1 ? 1 : -1) * s.x(), (i & 2 ? 1 : -1) * s.y(),
                                               (i & 4 ? 1 : -1) * s.z()));
        break;
      case Shape::kSphere:
        pts.push_back(X_WP.translation() + s.x() * down_W);
        break;
      case Shape::kCapsule:
        for (double end : {-1.0, 1.0})
          pts.push_back(X_WP * Eigen::Vector3d(0, 0, end * s.y()) + s.x() * down_W);
        break;
      case Shape::kCylinder:
        for (double end : {-1.0, 1.0})
          for (int k = 0; k < kRimPoints; ++k) {
            const double a = 2 * std::numbers::pi * k / kRimPoints;
            pts.push_back(X_WP * Eigen::Vector3d(s.x() * std::cos(a), s.x() * std::sin(a), end * s.y()));
          }
        break;
    }
  }
  SupportRegion r;
  if (pts.empty()) return r;
  r.z_W = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : pts) r.z_W = std::min(r.z_W, p.z());
  std::vector<Eigen::Vector2d> low;
  for (const Eigen::Vector3d& p : pts)
    if (p.z() <= r.z_W + tolerance_m) low.emplace_back(p.x(), p.y());
  r.hull_W = ConvexHull2d(std::move(low));
  return r;
}

}  // namespace graspscore

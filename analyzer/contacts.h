// Where a grasp holds the object and where the object stands on the table, from the
// object's geometry: the pads' first contacts when the fingers close (the pivot of the
// torque analysis) and the support region on the table (the slide model's table contact).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "analyzer/contact_set.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/pose.h"

namespace graspscore {

struct PartBound;

// Where the two pads first touch the object when the fingers close at a grasp.
struct GraspContacts {
  bool found = false;                                // both pads meet the object
  std::string why_not;                               // when not found: which pad misses
  Eigen::Vector3d plus_G = Eigen::Vector3d::Zero();  // +y pad's contact, in G [m]
  Eigen::Vector3d minus_G = Eigen::Vector3d::Zero(); // −y pad's contact, in G [m]
  // The pivot of the torque analysis: the contacts' midpoint (G's origin when not found).
  Eigen::Vector3d pivot_G = Eigen::Vector3d::Zero(); // [m]
  double separation_m = 0.0;  // distance between the contacts along y (the held width) [m]
  double patch_share = 0.0;   // share of the pad face lying on the object at the first touch (mean of both pads) [-]
  ContactSet set;             // every contact of both fingers as the simulation will have them (statics model)
};

// Resolution of the contact search over one pad's face.
struct ContactSearch {
  int rays_along_x = 13;          // rays over the pad's length [-]
  int rays_along_z = 7;           // rays over the pad's height [-]
  double tie_m = 5e-4;            // rays meeting the object within this of the first are one contact [m]
};

// Closes the pads (rectangles of the gripper's pad length × height at x = pad_center_x,
// inner faces at y = ±opening/2) along ∓y towards each other with the object fixed, and
// returns where each first meets the object: the centroid of the pad points whose rays
// along the closing direction reach the object within `tie_m` of the first. An opening of
// 0 means the gripper's maximum.
GraspContacts FindContacts(const ObjectModel& object, const GripperSpec& gripper, const Pose& X_OG,
                           double opening_m, const std::vector<PartBound>* bounds = nullptr,
                           const ContactSearch& search = {});

// The object's support on the table: the convex hull (counter-clockwise, in W's x–y plane)
// of its points within `tolerance_m` of its lowest point at the resting pose X_WO, and the
// height of that lowest point. Mesh parts contribute their vertices, boxes their corners,
// cylinders points around their rims, spheres and capsules their lowest points.
struct SupportRegion {
  std::vector<Eigen::Vector2d> hull_W;  // [m], counter-clockwise; 1 or 2 points when degenerate
  double z_W = 0.0;                     // height of the lowest point [m]
};

SupportRegion SupportOf(const ObjectModel& object, const Pose& X_WO, double tolerance_m = 1e-3);

// Convex hull of points in the plane, counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> points);

// True when p lies in the convex polygon (counter-clockwise); a degenerate polygon (a point
// or a segment) is thickened by `slack_m`.
bool InConvexPolygon(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& p,
                     double slack_m = 1e-9);

// The parameters λ ∈ [lo, hi] for which o + λ·d lies in the convex polygon (a degenerate
// polygon, a point or a segment, is thickened by `slack_m`); empty (lo > hi) when the line
// misses it.
struct LineClip {
  double lo = 1.0, hi = 0.0;
  bool empty() const { return lo > hi; }
};
LineClip ClipLine(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& o,
                  const Eigen::Vector2d& d, double slack_m = 1e-9);

// A convex polygon prepared for clipping many lines: its edges' outward normals computed
// once. Clip gives exactly ClipLine's result.
class ClipPolygon {
 public:
  // The polygon `hull` (counter-clockwise; a point or a segment is thickened by slack_m).
  ClipPolygon(const std::vector<Eigen::Vector2d>& hull, double slack_m = 1e-9);
  // ClipLine(hull, o, d, slack_m).
  LineClip Clip(const Eigen::Vector2d& o, const Eigen::Vector2d& d) const;

 private:
  struct Edge {
    Eigen::Vector2d a, n;  // a vertex and the outward unit normal
  };
  std::vector<Edge> edges_;
  bool empty_ = false;
};

}  // namespace graspscore

#include "analyzer/feasibility.h"

#include <algorithm>

#include "analyzer/geometry.h"
#include "analyzer/json_util.h"

namespace graspscore {

const char* CollisionName(Collision c) {
  switch (c) {
    case Collision::kNone: return "";
    case Collision::kGripperTable: return "gripper_penetrates_table";
    case Collision::kPalmObject: return "palm_penetrates_object";
    case Collision::kFingersAtWidth: return "fingers_penetrate_object_at_grasp_width";
    case Collision::kObjectWiderThanOpening: return "object_does_not_fit_opening";
    case Collision::kGripperObstacle: return "gripper_hits_obstacle";
  }
  return "?";
}

std::string Feasibility::Reason() const {
  if (feasible) return "";
  return (on_approach_path ? "approach_path_collides: " : "") + std::string(CollisionName(collision));
}

double ApproachOpening(const GripperSpec& gripper, double width_m, const ApproachParams& p) {
  return width_m > 0 ? std::min(gripper.max_opening_m, width_m + 2 * p.clearance_m) : gripper.max_opening_m;
}

namespace {

// Index of the first obstacle that the box (in W) enters by more than tolerance_m, with the
// obstacles grown by margin_m; −1 when none.
int BoxMeetsObstacle(const OrientedBox& box_W, const std::vector<Obstacle>& obstacles,
                     double tolerance_m, double margin_m) {
  OrientedBox shrunk = box_W;
  shrunk.half_extents_m = (box_W.half_extents_m.array() - tolerance_m).max(0.0);
  for (size_t i = 0; i < obstacles.size(); ++i) {
    OrientedBox grown = obstacles[i].box_W;
    grown.half_extents_m.array() += margin_m;
    if (BoxesOverlap(shrunk, grown)) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int GripperMeetsObstacle(const GripperSpec& gripper, const Pose& X_WG, double opening_m,
                         const std::vector<Obstacle>& obstacles, double penetration_m, double margin_m) {
  if (obstacles.empty()) return -1;
  for (const GripperBox& b : GripperBoxesAt(gripper, opening_m)) {
    const int k = BoxMeetsObstacle({X_WG * b.X_GB, b.half_extents_m}, obstacles, penetration_m, margin_m);
    if (k >= 0) return k;
  }
  return -1;
}

bool ObjectMeetsObstacle(const ObjectModel& object, const Pose& X_WO,
                         const std::vector<Obstacle>& obstacles, double margin_m) {
  for (const Obstacle& o : obstacles) {
    OrientedBox grown = o.box_W;
    grown.half_extents_m.array() += margin_m;
    const ConvexShape box = BoxShape(grown);
    for (const Part& part : object.parts)
      if (GjkIntersect(PartShape(part, X_WO), box)) return true;
  }
  return false;
}

Feasibility CheckGripperPose(const ObjectModel& object, const std::vector<PartBound>& bounds,
                             const GripperSpec& gripper, const Pose& X_OG, double opening_m,
                             double penetration_m, const std::vector<Obstacle>& obstacles,
                             double obstacle_margin_m) {
  Feasibility f;
  f.opening_m = opening_m;
  const std::vector<GripperBox> boxes = GripperBoxesAt(gripper, opening_m);
  const size_t n_palm = gripper.palm_boxes.size();
  for (const GripperBox& b : boxes)
    if (BoxBelowTable({object.X_WO * X_OG * b.X_GB, b.half_extents_m}, penetration_m)) {
      f.feasible = false;
      f.collision = Collision::kGripperTable;
      f.detail = b.name + " and the table";
      return f;
    }
  for (const GripperBox& b : boxes) {
    const int k = BoxMeetsObstacle({object.X_WO * X_OG * b.X_GB, b.half_extents_m}, obstacles, penetration_m,
                                   obstacle_margin_m);
    if (k < 0) continue;
    f.feasible = false;
    f.collision = Collision::kGripperObstacle;
    f.detail = b.name + " and " + obstacles[static_cast<size_t>(k)].name;
    return f;
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    const GripperBox& b = boxes[i];
    const int part = BoxPenetratesObject({X_OG * b.X_GB, b.half_extents_m}, object, bounds, penetration_m);
    if (part < 0) continue;
    f.feasible = false;
    f.collision = i < n_palm ? Collision::kPalmObject : Collision::kObjectWiderThanOpening;
    const std::string& name = object.parts[static_cast<size_t>(part)].name;
    f.detail = b.name + " and part " + std::to_string(part) + (name.empty() ? "" : " (" + name + ")");
    return f;
  }
  return f;
}

Feasibility CheckApproach(const ObjectModel& object, const std::vector<PartBound>& bounds,
                          const GripperSpec& gripper, const Pose& X_OG, double width_m,
                          const ApproachParams& p, const std::vector<Obstacle>& obstacles,
                          double obstacle_margin_m) {
  const auto check = [&](const Pose& X, double opening) {
    return CheckGripperPose(object, bounds, gripper, X, opening, p.penetration_m, obstacles, obstacle_margin_m);
  };
  if (width_m > 0) {  // the fingers must reach the grasp width without meeting anything else
    Feasibility closed = check(X_OG, width_m);
    if (!closed.feasible) {
      if (closed.collision == Collision::kObjectWiderThanOpening) closed.collision = Collision::kFingersAtWidth;
      return closed;
    }
  }
  double opening = ApproachOpening(gripper, width_m, p);
  Feasibility f = check(X_OG, opening);
  if (!f.feasible && f.collision == Collision::kObjectWiderThanOpening && opening < gripper.max_opening_m) {
    opening = gripper.max_opening_m;
    f = check(X_OG, opening);
  }
  if (!f.feasible) return f;
  const Eigen::Vector3d x_O = X_OG.linear().col(0);
  for (int i = 1; i <= p.checks; ++i) {
    Pose X = X_OG;
    const double back = p.distance_m * i / p.checks;
    X.translation() -= back * x_O;
    Feasibility g = check(X, opening);
    if (g.feasible) continue;
    g.on_approach_path = true;
    g.detail += ", " + FormatSig(1e3 * back) + " mm before the grasp";
    return g;
  }
  return f;
}

}  // namespace graspscore

// Whether the gripper can reach a grasp: the one collision check the proposer and the
// validator share, with the fingers at the approach opening, at the grasp pose and along
// the approach path, against the object at its resting pose and the table.
#pragma once

#include <string>
#include <vector>

#include "analyzer/geometry.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/pose.h"

namespace graspscore {

// A box standing on the table beside the object (clutter): the gripper must not enter it.
struct Obstacle {
  std::string name;
  OrientedBox box_W;  // centre, axes and half extents in W [m]
};

// How the hand approaches a grasp (the validator's protocol; the proposer checks the same).
struct ApproachParams {
  double distance_m = 0.05;      // the open hand starts this far back along −x [m]
  double clearance_m = 0.01;     // fingers open to the grasp width + 2 × this (≤ max) [m]
  int checks = 5;                // poses checked along the approach path [-]
  double penetration_m = 1e-4;   // overlaps deeper than this collide [m]
};

// The opening the fingers approach with: width + 2·clearance, at most the maximum; the
// maximum for a grasp without a width.
double ApproachOpening(const GripperSpec& gripper, double width_m, const ApproachParams& p);

// Why a gripper pose collides.
enum class Collision {
  kNone = 0,
  kGripperTable,         // a gripper box below the table top
  kPalmObject,           // a palm box in the object
  kFingersAtWidth,       // a finger in the object with the fingers at the grasp width
  kObjectWiderThanOpening,  // a finger in the object at the approach opening and at the widest
  kGripperObstacle,      // a gripper box in an obstacle
};

// "gripper_penetrates_table", "palm_penetrates_object",
// "fingers_penetrate_object_at_grasp_width", "object_does_not_fit_opening",
// "gripper_hits_obstacle" ("" for kNone).
const char* CollisionName(Collision c);

// The outcome of a feasibility check.
struct Feasibility {
  bool feasible = true;
  Collision collision = Collision::kNone;  // when not feasible: what collided
  bool on_approach_path = false;           // ... at a pose back along the approach, not at the grasp
  // "<CollisionName>" or "approach_path_collides: <CollisionName>" ("" when feasible).
  std::string Reason() const;
  std::string detail;         // what collided: "finger_+y and the table, 30 mm before the grasp"
  double opening_m = 0;       // the opening the check passed (or failed) with [m]
};

// Checks the gripper boxes at X_OG with the fingers at `opening_m` against the object
// (resting at object.X_WO), the table top z = 0 and the obstacles (each grown by
// `obstacle_margin_m` on every side). `bounds` are PartBounds(object).
Feasibility CheckGripperPose(const ObjectModel& object, const std::vector<PartBound>& bounds,
                             const GripperSpec& gripper, const Pose& X_OG, double opening_m,
                             double penetration_m, const std::vector<Obstacle>& obstacles = {},
                             double obstacle_margin_m = 0);

// The whole check: at the grasp pose with the fingers at the grasp width (when it has one),
// then with the approach opening (where the fingers meet the object there, with the maximum
// opening instead), then at `checks` poses back along −x up to distance_m with that opening.
// Obstacles (clutter) as in CheckGripperPose.
Feasibility CheckApproach(const ObjectModel& object, const std::vector<PartBound>& bounds,
                          const GripperSpec& gripper, const Pose& X_OG, double width_m,
                          const ApproachParams& p, const std::vector<Obstacle>& obstacles = {},
                          double obstacle_margin_m = 0);

// Index of the first obstacle (grown by margin_m) that a gripper box enters by more than
// penetration_m, with the gripper at X_WG and the fingers at opening_m; −1 when none.
int GripperMeetsObstacle(const GripperSpec& gripper, const Pose& X_WG, double opening_m,
                         const std::vector<Obstacle>& obstacles, double penetration_m, double margin_m);

// True when the object at X_WO comes within margin_m of an obstacle (its parts against the boxes).
bool ObjectMeetsObstacle(const ObjectModel& object, const Pose& X_WO,
                         const std::vector<Obstacle>& obstacles, double margin_m);

}  // namespace graspscore

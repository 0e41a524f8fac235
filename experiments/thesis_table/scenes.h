// The twelve cluttered scenes of the thesis' simulation table (chapter 4): one per built-in
// object, in the thesis' order. In scenes 1–6 the clutter is placed so that no stable lift
// grasp is reachable where the object lies; scenes 7–12 are seeded random placements.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analyzer/feasibility.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "experiments/thesis_table/planner.h"

namespace graspscore {

// A row of the thesis' table (Table 4.1).
struct ThesisRow {
  std::string object;      // built-in name
  double mass_kg = 0;      // as the thesis gives it [kg]
  double baseline = 0;     // the thesis' mean stability, Contact-GraspNet + RRT [1/rad]
  double ours = 0;         // the thesis' mean stability, analyzer + multi-modal planner [1/rad]
};

// The thesis' twelve rows in its order (scene k is row k).
const std::vector<ThesisRow>& ThesisRows();

// The thesis row of a built-in (nullptr when the thesis has none).
const ThesisRow* ThesisRowOf(const std::string& object);

// A scene: the object where it is placed and the boxes around it.
struct ClutterScene {
  int index = 0;                     // 1-based scene number
  bool blocked = false;              // designed so that no stable lift grasp is reachable
  ObjectModel object;                // at its placement (X_WO, resting)
  std::vector<Obstacle> obstacles;   // in W
  int stable_lift = 0;               // stable lift grasps the design saw (reachable without clutter)
  int stable_lift_reachable = 0;     // ... still reachable among the clutter
  std::string note;                  // how the design went, in one sentence
};

// Scene `index` (1–12) for `object` (its built-in resting pose): blocked for 1–6, random for
// 7–12; the seed drives the candidate boxes and the random placement.
ClutterScene MakeScene(int index, const ObjectModel& object, const GripperSpec& gripper, const PlannerOptions& o,
                       std::uint64_t seed);

// Scene 1–6: clutter chosen greedily among seeded candidates near the object's CoM (single
// boxes beside it, and shelves: a plate over it on two pillars, high enough to lift the object
// under it), each the one that leaves the fewest stable lift grasps reachable, kept only while
// a slide plan (PlanSlide) and a grasp for the baseline (BaselineGrasp) still exist, until
// none is reachable (or 8 pieces).
ClutterScene BlockedScene(int index, const ObjectModel& object, const GripperSpec& gripper,
                          const PlannerOptions& o, std::uint64_t seed);

// Scene 7–12: the object at a random place (±5 cm) and heading, 4 random boxes 2–10 cm from it.
ClutterScene RandomScene(int index, const ObjectModel& object, const GripperSpec& gripper,
                         const PlannerOptions& o, std::uint64_t seed);

// The object turned by yaw_rad about the vertical through its CoM and moved by (dx, dy).
ObjectModel Placed(const ObjectModel& object, double dx, double dy, double yaw_rad);

}  // namespace graspscore

// The pick planner of the thesis-table experiment (experiments/thesis_table/README.md): grasps
// proposed and analysed on the object where it rests, chosen among those the gripper reaches
// through the clutter; for the analyzer's plan, a slide to a place where a stable lift grasp is
// reachable (the thesis' multi-modal plan reduced to one slide).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/feasibility.h"
#include "analyzer/geometry.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"

namespace graspscore {

struct PlannerOptions {
  int count = 100;                   // grasps proposed on the object [-]
  std::uint64_t seed = 1;            // proposer seed [-]
  double obstacle_margin_m = 0.005;  // plans keep the gripper and the slid object this far from the clutter [m]
  double path_step_m = 0.01;         // a slide path is checked at this spacing [m]
  // At the end of a planned slide the lift grasp must be reachable with this margin, so that
  // it stays reachable when the slid object lands a few millimetres off the plan [m].
  double slide_target_margin_m = 0.012;
  // Slides tried, shortest first [m].
  std::vector<double> slide_distances_m = {0.06, 0.08, 0.10, 0.12, 0.15, 0.18, 0.21, 0.25, 0.30};
  ApproachParams approach;           // the validator's approach (ValidatorParams::Approach())
  double lift_height_m = 0.10;       // the validator's lift: the lifted object and hand must clear the clutter [m]
  AnalysisOptions analysis{0.5, 8, true, std::nullopt, {}};  // table friction, K slide directions (kept), model, pad
};

// The grasps of an object where it rests, proposed and analysed there.
struct PlanningSet {
  ObjectModel object;                // at its resting pose X_WO
  std::vector<PartBound> bounds;     // PartBounds(object)
  Analysis analysis;                 // grasps in the proposer's score order, best first
};

// Proposes o.count grasps on the object at object.X_WO and analyses them (K slide directions,
// each kept).
PlanningSet ProposeAndAnalyze(const ObjectModel& object, const GripperSpec& gripper, const PlannerOptions& o);

// Whether the gripper reaches grasp i of the set (approach path, opening, grasp) with the object
// at X_WO, clear of the table and of the obstacles grown by `margin_m`.
bool Reachable(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
               const PlannerOptions& o, double margin_m);

// The stable lift grasps of the set, least lift margin first (the analyzer's ranking).
std::vector<int> StableLiftGrasps(const PlanningSet& set);

// Whether the object held by grasp i at X_WO and the hand can rise by lift_height_m without
// meeting the obstacles grown by margin_m (a shelf over it, say).
bool LiftClear(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
               const PlannerOptions& o, double margin_m);

// Reachable and LiftClear: grasp i can be executed where the object is.
bool ReachableAndLiftable(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
                          const PlannerOptions& o, double margin_m);

// The baseline's choice: the best-scored grasp reachable (and clear to lift) with the object
// where the set has it.
std::optional<int> BaselineGrasp(const PlanningSet& set, const std::vector<Obstacle>& obstacles,
                                 const PlannerOptions& o);

// The analyzer's lift choice: the first of StableLiftGrasps reachable and clear to lift with
// the object at X_WO, keeping margin_m from the clutter (default: obstacle_margin_m).
std::optional<int> BestStableLift(const PlanningSet& set, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
                                  const PlannerOptions& o, std::optional<double> margin_m = std::nullopt);

// A slide that brings the object where a stable lift grasp is reachable.
struct SlidePlan {
  int grasp = -1;                    // the slide grasp (stable for sliding along the direction)
  int direction = -1;                // k of θ_k = 2πk/K in W
  Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  // the hand's (and the object's) motion [m]
  int lift_grasp = -1;               // the stable lift grasp reachable at the end
  double slide_margin = 0;           // the slide grasp's margin in that direction [-]
};

// The shortest slide (then the smallest slide margin) whose grasp is stable for sliding in its
// direction and reachable where the object lies, whose path keeps the object and the hand clear
// of the clutter, whose release (the approach path backwards) is clear at the end, and after
// which a stable lift grasp is reachable with slide_target_margin_m. Nothing when no such slide
// exists.
std::optional<SlidePlan> PlanSlide(const PlanningSet& set, const std::vector<Obstacle>& obstacles,
                                   const PlannerOptions& o);

}  // namespace graspscore

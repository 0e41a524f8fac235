#include "experiments/thesis_table/planner.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analyzer/proposer.h"
#include "analyzer/torque.h"

namespace graspscore {
namespace {

// The object moved by offset_W (the slide carries it with the hand).
Pose Shifted(const Pose& X_WO, const Eigen::Vector3d& offset_W) {
  Pose X = X_WO;
  X.translation() += offset_W;
  return X;
}

// How far (up to `distance`, in steps of path_step_m) the hand holding grasp i and the object
// can travel from where they are along u without meeting the clutter [m].
double ClearDistance(const PlanningSet& set, int i, const Eigen::Vector3d& u, double distance,
                     const std::vector<Obstacle>& obstacles, const PlannerOptions& o) {
  const Grasp& g = set.analysis.grasps[static_cast<size_t>(i)].grasp;
  const int steps = std::max(1, static_cast<int>(std::ceil(distance / o.path_step_m)));
  for (int k = 1; k <= steps; ++k) {
    const Pose X_WO = Shifted(set.object.X_WO, u * (distance * k / steps));
    if (ObjectMeetsObstacle(set.object, X_WO, obstacles, o.obstacle_margin_m) ||
        GripperMeetsObstacle(set.analysis.gripper, X_WO * g.X_OG, g.width_m, obstacles, o.approach.penetration_m,
                             o.obstacle_margin_m) >= 0)
      return distance * (k - 1) / steps;
  }
  return distance;
}

}  // namespace

PlanningSet ProposeAndAnalyze(const ObjectModel& object, const GripperSpec& gripper, const PlannerOptions& o) {
  ProposerParams pp;
  pp.count = o.count;
  pp.seed = o.seed;
  pp.approach = o.approach;
  PlanningSet set;
  set.object = object;
  set.bounds = PartBounds(object);
  const Proposal proposal = ProposeGrasps(object, gripper, pp);
  set.analysis = AnalyzeGrasps(object, gripper, ProposalGrasps(proposal), o.analysis);
  return set;
}

bool Reachable(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
               const PlannerOptions& o, double margin_m) {
  const Grasp& g = set.analysis.grasps[static_cast<size_t>(i)].grasp;
  ObjectModel at = set.object;
  at.X_WO = X_WO;
  return CheckApproach(at, set.bounds, set.analysis.gripper, g.X_OG, g.width_m, o.approach, obstacles, margin_m)
      .feasible;
}

bool LiftClear(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
               const PlannerOptions& o, double margin_m) {
  const Grasp& g = set.analysis.grasps[static_cast<size_t>(i)].grasp;
  const int steps = std::max(1, static_cast<int>(std::ceil(o.lift_height_m / o.path_step_m)));
  for (int k = 1; k <= steps; ++k) {
    const Pose X = Shifted(X_WO, Eigen::Vector3d(0, 0, o.lift_height_m * k / steps));
    if (ObjectMeetsObstacle(set.object, X, obstacles, margin_m) ||
        GripperMeetsObstacle(set.analysis.gripper, X * g.X_OG, g.width_m, obstacles, o.approach.penetration_m,
                             margin_m) >= 0)
      return false;
  }
  return true;
}

bool ReachableAndLiftable(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
                          const PlannerOptions& o, double margin_m) {
  return Reachable(set, i, X_WO, obstacles, o, margin_m) && LiftClear(set, i, X_WO, obstacles, o, margin_m);
}

std::vector<int> StableLiftGrasps(const PlanningSet& set) {
  std::vector<int> stable;
  for (size_t i = 0; i < set.analysis.grasps.size(); ++i)
    if (set.analysis.grasps[i].lift.stable) stable.push_back(static_cast<int>(i));
  std::stable_sort(stable.begin(), stable.end(), [&](int a, int b) {
    return set.analysis.grasps[static_cast<size_t>(a)].lift.margin < set.analysis.grasps[static_cast<size_t>(b)].lift.margin;
  });
  return stable;
}

std::optional<int> BaselineGrasp(const PlanningSet& set, const std::vector<Obstacle>& obstacles,
                                 const PlannerOptions& o) {
  for (size_t i = 0; i < set.analysis.grasps.size(); ++i)
    if (Reachable(set, static_cast<int>(i), set.object.X_WO, obstacles, o, o.obstacle_margin_m) &&
        LiftClear(set, static_cast<int>(i), set.object.X_WO, obstacles, o, o.obstacle_margin_m))
      return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> BestStableLift(const PlanningSet& set, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
                                  const PlannerOptions& o, std::optional<double> margin_m) {
  const double margin = margin_m.value_or(o.obstacle_margin_m);
  for (int i : StableLiftGrasps(set))
    if (ReachableAndLiftable(set, i, X_WO, obstacles, o, margin)) return i;
  return std::nullopt;
}

std::optional<SlidePlan> PlanSlide(const PlanningSet& set, const std::vector<Obstacle>& obstacles,
                                   const PlannerOptions& o) {
  const std::vector<double> theta = SlideDirections(o.analysis.slide_directions);
  // Candidate (grasp, direction) pairs: stable for sliding that way and reachable here.
  std::vector<SlidePlan> pairs;
  for (size_t i = 0; i < set.analysis.grasps.size(); ++i) {
    const GraspAnalysis& g = set.analysis.grasps[i];
    if (!Reachable(set, static_cast<int>(i), set.object.X_WO, obstacles, o, o.obstacle_margin_m)) continue;
    for (size_t k = 0; k < g.slide_per_direction.size() && k < theta.size(); ++k)
      if (g.slide_per_direction[k].margin <= 1.0)
        pairs.push_back({static_cast<int>(i), static_cast<int>(k), Eigen::Vector3d::Zero(), -1,
                         g.slide_per_direction[k].margin});
  }
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const SlidePlan& a, const SlidePlan& b) { return a.slide_margin < b.slide_margin; });
  const double longest = *std::max_element(o.slide_distances_m.begin(), o.slide_distances_m.end());
  std::vector<double> clear(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const double t = theta[static_cast<size_t>(pairs[p].direction)];
    clear[p] = ClearDistance(set, pairs[p].grasp, {std::cos(t), std::sin(t), 0}, longest, obstacles, o);
  }
  for (double d : o.slide_distances_m)
    for (size_t p = 0; p < pairs.size(); ++p) {
      if (clear[p] + 1e-9 < d) continue;
      const double t = theta[static_cast<size_t>(pairs[p].direction)];
      const Pose X_end = Shifted(set.object.X_WO, d * Eigen::Vector3d(std::cos(t), std::sin(t), 0));
      if (!Reachable(set, pairs[p].grasp, X_end, obstacles, o, o.obstacle_margin_m)) continue;  // the release
      const std::optional<int> lift = BestStableLift(set, X_end, obstacles, o, o.slide_target_margin_m);
      if (!lift) continue;
      SlidePlan plan = pairs[p];
      plan.offset_W = X_end.translation() - set.object.X_WO.translation();
      plan.lift_grasp = *lift;
      return plan;
    }
  return std::nullopt;
}

}  // namespace graspscore

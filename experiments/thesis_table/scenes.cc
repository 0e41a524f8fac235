#include "experiments/thesis_table/scenes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "analyzer/error.h"
#include "analyzer/seed.h"
#include "analyzer/json_util.h"

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A box standing on the table: centre (x, y) at half its height, turned by yaw.
Obstacle BoxOnTable(const std::string& name, double x, double y, double yaw, const Eigen::Vector3d& half) {
  Obstacle o;
  o.name = name;
  o.box_W.X_AB.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  o.box_W.X_AB.translation() = Eigen::Vector3d(x, y, half.z());
  o.box_W.half_extents_m = half;
  return o;
}

// Distance from the object at rest to a box [m] (0 when they meet).
double GapToObject(const ObjectModel& object, const OrientedBox& box) {
  const ConvexShape b = BoxShape(box);
  double gap = 1e9;
  for (const Part& part : object.parts) gap = std::min(gap, GjkDistance(PartShape(part, object.X_WO), b));
  return gap;
}

// Moves the box out from q along u until its gap to the object is `gap` (bisection); false
// when the object is not in that direction.
bool PlaceAtGap(const ObjectModel& object, Obstacle& o, const Eigen::Vector2d& q, const Eigen::Vector2d& u,
                double gap) {
  double lo = 0, hi = 0.5;
  const auto at = [&](double r) {
    o.box_W.X_AB.translation().head<2>() = q + r * u;
    return GapToObject(object, o.box_W);
  };
  if (at(hi) < gap) return false;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(mid) < gap ? lo : hi) = mid;
  }
  at(hi);
  return true;
}

// True when the box comes within margin_m of one of `chosen`.
bool Crowds(const Obstacle& o, const std::vector<Obstacle>& chosen, double margin_m) {
  OrientedBox grown = o.box_W;
  grown.half_extents_m.array() += margin_m;
  for (const Obstacle& c : chosen)
    if (BoxesOverlap(grown, c.box_W)) return true;
  return false;
}

// The object's CoM in W and its long horizontal axis (principal axis of its parts' centres and
// bounding spheres).
void CentreAndAxis(const ObjectModel& object, Eigen::Vector2d* c, Eigen::Vector2d* axis) {
  const Eigen::Vector3d com = object.X_WO * object.props_O.com_m;
  *c = com.head<2>();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const PartBound& b : PartBounds(object)) {
    const Eigen::Vector2d d = (object.X_WO * b.center_O).head<2>() - *c;
    cov += d * d.transpose() + 0.25 * b.radius_m * b.radius_m * Eigen::Matrix2d::Identity();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  *axis = es.eigenvectors().col(1).normalized();
}

// A candidate box beside the object near its CoM: random size and heading, 10–22 mm from it.
std::vector<Obstacle> BoxNearCom(const ObjectModel& object, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::Vector2d c, axis;
  CentreAndAxis(object, &c, &axis);
  const Eigen::Vector3d half(0.015 + 0.025 * U(rng), 0.015 + 0.025 * U(rng), 0.03 + 0.06 * U(rng));
  const double heading = std::atan2(axis.y(), axis.x()) + (U(rng) < 0.5 ? 0.0 : kPi / 4 * (2 * U(rng) - 1));
  Obstacle o = BoxOnTable("box", 0, 0, heading, half);
  const Eigen::Vector2d q = c + axis * (0.06 * (2 * U(rng) - 1));
  const double phi = 2 * kPi * U(rng);
  if (!PlaceAtGap(object, o, q, {std::cos(phi), std::sin(phi)}, 0.010 + 0.012 * U(rng))) return {};
  return {o};
}

// The object's highest point in W [m].
double TopOf(const ObjectModel& object) {
  double top = 0;
  for (const Part& part : object.parts) top = std::max(top, PartShape(part, object.X_WO).Support(Eigen::Vector3d::UnitZ()).z());
  return top;
}

// A candidate shelf over the object near its CoM: a plate on two pillars that stand 10–30 mm
// beside it, across the object's long axis, high enough that the object can be lifted by
// `lift_m` under it (15–40 mm more), low enough to be in the way of a hand reaching down.
std::vector<Obstacle> ShelfNearCom(const ObjectModel& object, double lift_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::Vector2d c, axis;
  CentreAndAxis(object, &c, &axis);
  const Eigen::Vector2d across(-axis.y(), axis.x());
  const double heading = std::atan2(axis.y(), axis.x());
  const double bottom = TopOf(object) + lift_m + 0.015 + 0.025 * U(rng), along = 0.02 + 0.05 * U(rng);
  const Eigen::Vector2d q = c + axis * (0.05 * (2 * U(rng) - 1));
  std::vector<Obstacle> shelf;
  for (double side : {1.0, -1.0}) {
    Obstacle pillar = BoxOnTable("pillar", 0, 0, heading, {along, 0.015, 0.5 * bottom + 0.01});
    if (!PlaceAtGap(object, pillar, q, side * across, 0.010 + 0.020 * U(rng))) return {};
    shelf.push_back(pillar);
  }
  const Eigen::Vector2d a = shelf[0].box_W.X_AB.translation().head<2>(), b = shelf[1].box_W.X_AB.translation().head<2>();
  Obstacle plate = BoxOnTable("shelf", 0, 0, heading, {along, 0.5 * (a - b).norm() + 0.015, 0.01});
  plate.box_W.X_AB.translation() = Eigen::Vector3d(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), bottom + 0.01);
  shelf.push_back(plate);
  return shelf;
}

// Names a group of boxes for the k-th place in a scene ("box 2", "shelf 3", "pillar 3", ...).
void NameGroup(std::vector<Obstacle>& group, int k) {
  for (Obstacle& o : group) o.name = o.name.substr(0, o.name.find(' ')) + " " + std::to_string(k);
}

// The stable lift grasps reachable and clear to lift with the object where the set has it,
// among `obstacles` (exact check, no margin).
std::vector<int> ReachableStableLifts(const PlanningSet& set, const std::vector<int>& among,
                                      const std::vector<Obstacle>& obstacles, const PlannerOptions& o) {
  std::vector<int> out;
  for (int i : among)
    if (ReachableAndLiftable(set, i, set.object.X_WO, obstacles, o, 0.0))
      out.push_back(i);
  return out;
}

}  // namespace

const std::vector<ThesisRow>& ThesisRows() {
  static const std::vector<ThesisRow> rows = {
      {"hammer", 0.10, 1.04, 9.06},     {"pan", 0.16, 1.71, 5.91},        {"candy_bar", 0.16, 0.00, 32.6},
      {"microphone", 0.10, 23.5, 41.6}, {"level", 0.51, 0.00, 6.23},      {"wrench", 0.12, 0.00, 13.5},
      {"tissue_box", 0.80, 3.92, 4.36}, {"cereal", 0.12, 5.94, 25.3},     {"can", 0.10, 19.3, 68.6},
      {"caliper", 0.18, 5.06, 8.29},    {"dispenser", 0.25, 0.71, 35.9},  {"remote", 0.23, 0.35, 5.11},
  };
  return rows;
}

const ThesisRow* ThesisRowOf(const std::string& object) {
  for (const ThesisRow& r : ThesisRows())
    if (r.object == object) return &r;
  return nullptr;
}

ObjectModel Placed(const ObjectModel& object, double dx, double dy, double yaw_rad) {
  ObjectModel placed = object;
  Eigen::Vector3d c = object.X_WO * object.props_O.com_m;
  c.z() = 0;
  Pose turn = Pose::Identity();
  turn.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turn.translation() = c + Eigen::Vector3d(dx, dy, 0) - turn.linear() * c;
  placed.X_WO = turn * object.X_WO;
  return placed;
}

ClutterScene BlockedScene(int index, const ObjectModel& object, const GripperSpec& gripper,
                          const PlannerOptions& o, std::uint64_t seed) {
  ClutterScene scene;
  scene.index = index;
  scene.blocked = true;
  scene.object = object;
  const PlanningSet set = ProposeAndAnalyze(object, gripper, o);
  std::vector<int> remaining = ReachableStableLifts(set, StableLiftGrasps(set), {}, o);
  scene.stable_lift = static_cast<int>(remaining.size());
  std::mt19937_64 rng(MixSeed(seed ^ MixSeed(static_cast<std::uint64_t>(index))));
  std::vector<std::vector<Obstacle>> candidates;  // single boxes and shelves
  for (int n = 0; n < 600; ++n) {
    std::vector<Obstacle> c = n % 3 == 2 ? ShelfNearCom(object, o.lift_height_m, rng) : BoxNearCom(object, rng);
    if (!c.empty()) candidates.push_back(std::move(c));
  }
  for (int placed = 1; !remaining.empty() && placed <= 8; ++placed) {
    // Candidates by how many of the remaining grasps they leave reachable (fewest first).
    std::vector<std::pair<size_t, size_t>> order;  // (left reachable, candidate)
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (std::any_of(candidates[c].begin(), candidates[c].end(),
                      [&](const Obstacle& b) { return Crowds(b, scene.obstacles, 0.005); }))
        continue;
      const size_t left = ReachableStableLifts(set, remaining, candidates[c], o).size();
      if (left < remaining.size()) order.push_back({left, c});
    }
    std::stable_sort(order.begin(), order.end());
    bool added = false;
    for (size_t t = 0; t < order.size() && t < 40 && !added; ++t) {
      std::vector<Obstacle> group = candidates[order[t].second];
      NameGroup(group, placed);
      std::vector<Obstacle> trial = scene.obstacles;
      trial.insert(trial.end(), group.begin(), group.end());
      // The analyzer's plan must stay possible, and the baseline must keep a grasp to lift.
      if (!BaselineGrasp(set, trial, o) || !PlanSlide(set, trial, o)) continue;
      scene.obstacles = trial;
      remaining = ReachableStableLifts(set, remaining, scene.obstacles, o);
      added = true;
    }
    if (!added) break;
  }
  scene.stable_lift_reachable = static_cast<int>(remaining.size());
  scene.note = std::to_string(scene.obstacles.size()) + (scene.obstacles.size() == 1 ? " box leaves " : " boxes leave ") + std::to_string(remaining.size()) +
               " of the " + std::to_string(scene.stable_lift) + " stable lift grasps reachable" +
               (remaining.empty() ? "" : " (no further box keeps a slide plan)");
  return scene;
}

ClutterScene RandomScene(int index, const ObjectModel& object, const GripperSpec& gripper,
                         const PlannerOptions& o, std::uint64_t seed) {
  std::mt19937_64 rng(MixSeed(seed ^ MixSeed(static_cast<std::uint64_t>(index))));
  std::uniform_real_distribution<double> U(0.0, 1.0);
  ClutterScene scene;
  scene.index = index;
  const double dx = 0.05 * (2 * U(rng) - 1), dy = 0.05 * (2 * U(rng) - 1);
  scene.object = Placed(object, dx, dy, 2 * kPi * U(rng));
  Eigen::Vector2d c, axis;
  CentreAndAxis(scene.object, &c, &axis);
  for (int tries = 0; tries < 400 && scene.obstacles.size() < 4; ++tries) {
    const Eigen::Vector3d half(0.02 + 0.03 * U(rng), 0.02 + 0.03 * U(rng), 0.03 + 0.09 * U(rng));
    Obstacle b = BoxOnTable("box " + std::to_string(scene.obstacles.size() + 1), 0, 0, 2 * kPi * U(rng), half);
    const double phi = 2 * kPi * U(rng);
    if (!PlaceAtGap(scene.object, b, c, {std::cos(phi), std::sin(phi)}, 0.02 + 0.08 * U(rng))) continue;
    if (!Crowds(b, scene.obstacles, 0.01)) scene.obstacles.push_back(b);
  }
  const PlanningSet set = ProposeAndAnalyze(scene.object, gripper, o);
  const std::vector<int> stable = ReachableStableLifts(set, StableLiftGrasps(set), {}, o);
  scene.stable_lift = static_cast<int>(stable.size());
  scene.stable_lift_reachable = static_cast<int>(ReachableStableLifts(set, stable, scene.obstacles, o).size());
  scene.note = "random placement (" + FormatFixed(1e3 * dx, 0) + ", " + FormatFixed(1e3 * dy, 0) + ") mm, " +
               std::to_string(scene.obstacles.size()) + " boxes; " + std::to_string(scene.stable_lift_reachable) +
               " of " + std::to_string(scene.stable_lift) + " stable lift grasps reachable";
  return scene;
}

ClutterScene MakeScene(int index, const ObjectModel& object, const GripperSpec& gripper, const PlannerOptions& o,
                       std::uint64_t seed) {
  if (index < 1 || index > 12) ThrowInput("thesis-table", "scene", "must be 1–12, got " + std::to_string(index));
  return index <= 6 ? BlockedScene(index, object, gripper, o, seed) : RandomScene(index, object, gripper, o, seed);
}

}  // namespace graspscore

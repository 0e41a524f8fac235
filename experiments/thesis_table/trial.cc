#include "experiments/thesis_table/trial.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "analyzer/json_util.h"
#include "analyzer/pose.h"
#include "analyzer/seed.h"

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;

// What a trial runs on: the scene built with the object placed, the planner's grasps where it
// settled, and the runner.
struct Setting {
  Scene scene;
  ObjectModel placed;   // the object as placed (before settling)
  PlanningSet set;      // at the settled pose
};

// The object of trial t placed with its perturbation; the scene built and settled around it.
Setting Place(const ClutterScene& cs, const TrialSetup& s, TrialResult& r) {
  std::mt19937_64 rng(r.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  r.placement = {s.tolerances.placement_m * U(rng), s.tolerances.placement_m * U(rng),
                 s.tolerances.placement_rad * U(rng)};
  Setting st;
  st.placed = Placed(cs.object, r.placement.x(), r.placement.y(), r.placement.z());
  st.scene = BuildScene(st.placed, s.gripper, s.scene, cs.obstacles);
  ObjectModel at_rest = st.placed;
  at_rest.X_WO = st.scene.X_WO_settled;
  st.set = ProposeAndAnalyze(at_rest, s.gripper, s.planner);
  return st;
}

// Grasp i of the set as executed: its pose perturbed within the tolerances (drawn from the
// trial's seed and the grasp), drawn again while the planner's collision check refuses it.
Grasp Executed(const PlanningSet& set, int i, const Pose& X_WO, const std::vector<Obstacle>& obstacles,
               const TrialSetup& s, std::uint64_t seed) {
  const Grasp& planned = set.analysis.grasps[static_cast<size_t>(i)].grasp;
  std::uint64_t h = seed;
  for (unsigned char c : planned.id) h = MixSeed(h ^ c);
  std::mt19937_64 rng(h);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  ObjectModel at = set.object;
  at.X_WO = X_WO;
  for (int draw = 0; draw < 50; ++draw) {
    Grasp g = planned;
    Eigen::Vector3d axis(U(rng), U(rng), U(rng));
    axis = axis.norm() > 1e-9 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d dp(U(rng), U(rng), U(rng));
    Pose delta = Pose::Identity();
    delta.linear() = Eigen::AngleAxisd(s.tolerances.pose_noise_rad * U(rng), axis).toRotationMatrix();
    delta.translation() = s.tolerances.pose_noise_m * dp;
    g.X_OG = planned.X_OG * delta;
    if (CheckApproach(at, set.bounds, set.analysis.gripper, g.X_OG, g.width_m, s.planner.approach, obstacles).feasible)
      return g;
  }
  return planned;
}

// Grasps set.analysis.grasps[i] (from the settled scene, or here when `here`), lifts and holds.
void Pick(RolloutRunner& runner, const Setting& st, const PlanningSet& set, int i, bool here, const Pose& X_WO,
          const TrialSetup& s, TrialResult& r, const TrialMoment& moment) {
  const GraspAnalysis& g = set.analysis.grasps[static_cast<size_t>(i)];
  r.planned = true;
  r.grasp = g.grasp.id;
  r.lift_margin = g.lift.margin;
  r.predicted_stable = g.lift.stable;
  const Grasp executed = Executed(set, i, X_WO, st.scene.obstacles, s, r.seed);
  const PreparedGrasp prepared = here ? runner.PrepareHere(executed, X_WO, r.seed) : runner.Prepare(executed, r.seed);
  if (moment && prepared.feasible) moment(r.slid ? "regrasped" : "grasped", st.scene, runner.data());
  r.pick = runner.LiftAndHold(prepared, [&] {
    if (moment) moment("lifted", st.scene, runner.data());
  });
  if (moment && prepared.feasible) moment("end of the 5 s hold", st.scene, runner.data());
  r.held = prepared.feasible && r.pick.outcome != Outcome::kDropped && r.pick.outcome != Outcome::kSimError;
  r.stability = r.held ? r.pick.stability : 0.0;
}

// Ours when no stable lift grasp is reachable where the object lies: slide, let go, replan, pick.
void SlideThenPick(RolloutRunner& runner, Setting& st, const TrialSetup& s, TrialResult& r,
                   const TrialMoment& moment) {
  const std::optional<SlidePlan> plan = PlanSlide(st.set, st.scene.obstacles, s.planner);
  if (!plan) {
    r.plan_note = "no stable lift grasp is reachable and no slide leads to one";
    return;
  }
  const GraspAnalysis& g = st.set.analysis.grasps[static_cast<size_t>(plan->grasp)];
  r.slid = true;
  r.slide_grasp = g.grasp.id;
  r.slide_offset_W = plan->offset_W;
  const Eigen::Vector3d com0 = st.set.object.X_WO * st.placed.props_O.com_m;
  const PreparedGrasp prepared = runner.Prepare(Executed(st.set, plan->grasp, st.set.object.X_WO, st.scene.obstacles, s, r.seed), r.seed);
  if (!prepared.feasible) {
    r.plan_note = "the slide grasp failed: " + prepared.reason;
    r.slide_outcome = prepared.outcome;
    return;
  }
  if (moment) moment("slide grasp", st.scene, runner.data());
  const RolloutResult slide = runner.SlideBy(prepared, plan->offset_W);
  r.slide_outcome = slide.outcome;
  r.slide_rotation_rad = slide.rotation_rad;
  if (moment) moment("after the slide", st.scene, runner.data());
  const Pose X_WO = runner.Release();
  r.slide_moved_m = (X_WO * st.placed.props_O.com_m - com0).norm();
  if (moment) moment("released", st.scene, runner.data());
  ObjectModel moved = st.placed;
  moved.X_WO = X_WO;
  const PlanningSet after = ProposeAndAnalyze(moved, s.gripper, s.planner);
  const std::optional<int> lift = BestStableLift(after, X_WO, st.scene.obstacles, s.planner);
  if (!lift) {
    r.plan_note = "after the slide no stable lift grasp is reachable where the object came to rest";
    return;
  }
  r.plan_note = "slid " + FormatFixed(1e3 * plan->offset_W.norm(), 0) + " mm with " + r.slide_grasp;
  Pick(runner, st, after, *lift, true, X_WO, s, r, moment);
}

}  // namespace

const char* PickMethodName(PickMethod m) { return m == PickMethod::kBaseline ? "baseline" : "ours"; }

TrialResult RunTrial(const ClutterScene& cs, PickMethod method, int trial, const TrialSetup& s,
                     const TrialMoment& moment) {
  TrialResult r;
  r.object = cs.object.name;
  r.scene = cs.index;
  r.method = method;
  r.trial = trial;
  r.seed = MixSeed(s.seed ^ MixSeed(static_cast<std::uint64_t>(cs.index) * 1000 + static_cast<std::uint64_t>(trial)));
  Setting st = Place(cs, s, r);
  ValidatorParams vp = s.validator;
  vp.stop_when_decided = false;
  vp.pose_noise_m = vp.pose_noise_rad = 0;  // the trial perturbs its grasps itself (Executed)
  RolloutRunner runner(st.scene, vp);
  if (moment) {
    ResetToSettled(st.scene, runner.data());
    mj_forward(st.scene.model.get(), runner.data());
    moment("start", st.scene, runner.data());
  }
  const std::optional<int> choice = method == PickMethod::kBaseline
                                        ? BaselineGrasp(st.set, cs.obstacles, s.planner)
                                        : BestStableLift(st.set, st.set.object.X_WO, cs.obstacles, s.planner);
  if (choice) {
    r.plan_note = method == PickMethod::kBaseline ? "best-scored reachable grasp" : "stable lift grasp reachable";
    Pick(runner, st, st.set, *choice, false, st.set.object.X_WO, s, r, moment);
  } else if (method == PickMethod::kOurs) {
    SlideThenPick(runner, st, s, r, moment);
  } else {
    r.plan_note = "no grasp is reachable";
  }
  return r;
}

nlohmann::json TrialToJson(const TrialResult& t) {
  const double deg = 180.0 / kPi;
  nlohmann::json j = {{"object", t.object}, {"scene", t.scene}, {"method", PickMethodName(t.method)},
                      {"trial", t.trial}, {"seed", t.seed},
                      {"placement", {{"dx_m", t.placement.x()}, {"dy_m", t.placement.y()}, {"yaw_deg", deg * t.placement.z()}}},
                      {"planned", t.planned}, {"plan", t.plan_note}, {"slid", t.slid}};
  if (t.slid)
    j["slide"] = {{"grasp", t.slide_grasp}, {"offset_m", Vec3ToJson(t.slide_offset_W)},
                  {"outcome", OutcomeName(t.slide_outcome)}, {"dR_deg", deg * t.slide_rotation_rad},
                  {"object_moved_m", t.slide_moved_m}};
  if (!t.grasp.empty()) {
    j["grasp"] = t.grasp;
    j["lift_margin"] = t.lift_margin;
    j["predicted_stable"] = t.predicted_stable;
    const RolloutResult& p = t.pick;
    j["pick"] = {{"outcome", OutcomeName(p.outcome)}, {"reason", p.reason}, {"grasped", p.grasped},
                 {"dR_deg", deg * p.rotation_rad}, {"max_dR_deg", deg * p.max_rotation_rad},
                 {"slip_m", p.slip_m}, {"palm_contact", p.contacts.palm},
                 {"gripper_touched_table_or_clutter", p.contacts.gripper_table}};
  }
  j["held"] = t.held;
  j["stability"] = t.stability;
  return j;
}

}  // namespace graspscore

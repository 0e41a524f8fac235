#include "validator/probe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "tests/mjcf/sim_test_util.h"

namespace graspscore {
namespace {

using testing::BoxObject;
using testing::TopDownGrasp;
using ProbeTest = testing::MujocoTest;

// A short ramp: the couple grows by e every 0.5 s (rate τ / 0.5 s).
ValidatorParams ShortRamps() {
  ValidatorParams v;
  v.critical_time_constant_s = 0.5;
  v.critical_constant_loads = false;  // as ProbeGrasps measures
  return v;
}

// The onset torque of one ramp (axis 0, 1, 2 and sign) of a probe.
double Onset(const GraspProbe& g, int axis, int sign = 1) {
  for (const RampResult& r : g.ramps)
    if (r.axis == axis && r.sign == sign) return r.onset_Nm;
  ADD_FAILURE() << "no ramp about axis " << axis << " sign " << sign;
  return std::nan("");
}

GraspProbe ProbeOne(const ObjectModel& object, const Grasp& grasp, const SceneOptions& options,
                    const ProbeParams& params, const ValidatorParams& ramps, double grip_force_N = 100.0) {
  GripperSpec gripper = DefaultGripperSpec();
  gripper.grip_force_N = grip_force_N;
  const Scene scene = BuildScene(object, gripper, options);
  RolloutRunner runner(scene, ramps);
  GraspProbe g = ProbeGrasp(runner, scene, grasp, params);
  EXPECT_TRUE(g.feasible) << g.reason;
  return g;
}

// A flat pad presses a patch on a box's face: the twist about the closing axis y is held by
// friction over the patch, the tilt about z by the pressure moving to the pad's ends over
// its 6 cm length plus friction across the box's width, so τz > τy. Checked for the grid pad
// and for the default pad (a point contact with a 1 mm patch's torsion).
TEST_F(ProbeTest, PadHoldsMoreAboutZThanAboutTheClosingAxis) {
  ProbeParams p;
  p.axes = {false, true, true};
  p.both_signs = false;
  ValidatorParams v = ShortRamps();
  const double w = 0.04;
  for (PadModel model : {PadModel::kGrid, PadModel::kDome}) {
    SceneOptions o;
    o.pad.model = model;
    // The grid's limits are N·m: start its ramp higher to keep the test short.
    v.critical_couple_start_Nm = model == PadModel::kGrid ? 0.2 : 0.02;
    const GraspProbe g = ProbeOne(ProbeBox(w, 0.8), ProbeBoxGrasp(w), o, p, v);
    ASSERT_EQ(g.ramps.size(), 2u);
    for (const RampResult& r : g.ramps) EXPECT_TRUE(r.turned) << PadModelName(model) << " " << r.trigger;
    EXPECT_GT(Onset(g, 2), Onset(g, 1)) << PadModelName(model);
    if (model == PadModel::kGrid) {
      // Friction over a 57 × 26 mm patch: 2 · μ · F · r̄ with r̄ ≈ 15–25 mm.
      EXPECT_GT(Onset(g, 1), 2.0);
      EXPECT_LT(Onset(g, 1), 5.0);
    } else {
      // 2 · F · (2/3) · μ · a = 0.107 N·m.
      EXPECT_NEAR(Onset(g, 1), 0.107, 0.02);
    }
  }
}

// Friction and the pressure couple both scale with the normal force: halving the grip
// halves the limits (to within the soft contacts' slack).
TEST_F(ProbeTest, LimitsGrowWithTheGripForce) {
  ProbeParams p;
  p.axes = {true, true, false};
  p.both_signs = false;
  const double w = 0.04;
  const GraspProbe weak = ProbeOne(ProbeBox(w, 0.8), ProbeBoxGrasp(w), SceneOptions{}, p, ShortRamps(), 50.0);
  const GraspProbe strong = ProbeOne(ProbeBox(w, 0.8), ProbeBoxGrasp(w), SceneOptions{}, p, ShortRamps(), 100.0);
  for (int axis : {0, 1}) {
    EXPECT_GT(Onset(strong, axis), 1.6 * Onset(weak, axis)) << "axis " << axis;
    EXPECT_LT(Onset(strong, axis), 2.4 * Onset(weak, axis)) << "axis " << axis;
  }
}

// A box held at its centre of mass, gravity on: every axis and sign turns at a finite,
// positive torque below the cap; the couple turns the box without pushing it out of the
// grasp; the ramp is slow enough that halving its rate changes no onset by more than 10 %
// (the dome's rolling contact about x and z has no sharp onset: 7 % between the signs).
TEST_F(ProbeTest, BoxHeldAtItsComTurnsAtFinitePositiveTorquesAboutEveryAxis) {
  const ObjectModel box = BoxObject({0.028, 0.02, 0.045}, 0.2, 0.8);
  Grasp g;  // from the side at the centre: approach +x_O, closing y_O, the palm 4 mm behind the box
  g.id = "com";
  g.width_m = 0.04;
  ProbeParams p;
  ValidatorParams v;  // the shipped ramp, T = 1 s
  const GraspProbe fast = ProbeOne(box, g, SceneOptions{}, p, v);
  ASSERT_EQ(fast.ramps.size(), 6u);
  for (const RampResult& r : fast.ramps) {
    EXPECT_TRUE(r.turned) << "axis " << r.axis << " sign " << r.sign << ": " << r.trigger << " " << r.reason;
    EXPECT_TRUE(std::isfinite(r.onset_Nm));
    EXPECT_GT(r.onset_Nm, v.critical_couple_start_Nm);
    EXPECT_LT(r.onset_Nm, v.critical_couple_max_Nm);
  }
  // Symmetric box, symmetric grasp: both signs alike.
  for (int axis : {0, 1, 2}) EXPECT_NEAR(Onset(fast, axis, 1), Onset(fast, axis, -1), 0.1 * Onset(fast, axis, 1));

  v.critical_time_constant_s *= 2;
  p.both_signs = false;
  const GraspProbe slow = ProbeOne(box, g, SceneOptions{}, p, v);
  for (int axis : {0, 1, 2})
    EXPECT_NEAR(Onset(slow, axis), Onset(fast, axis), 0.1 * Onset(fast, axis)) << "axis " << axis;
}

// An object that is not grasped is reported, not probed.
TEST_F(ProbeTest, GraspThatMissesTheObjectIsNotProbed) {
  const ObjectModel box = BoxObject({0.03, 0.02, 0.03}, 0.2, 0.8);
  const Scene scene = BuildScene(box, DefaultGripperSpec(), SceneOptions{});
  RolloutRunner runner(scene, ValidatorParams{});
  Grasp g;
  g.id = "air";
  g.X_OG = TopDownGrasp({0.0, 0.0, 0.2});  // 17 cm above the box
  const GraspProbe probe = ProbeGrasp(runner, scene, g, ProbeParams{});
  EXPECT_FALSE(probe.feasible);
  EXPECT_TRUE(probe.ramps.empty());
  EXPECT_FALSE(probe.reason.empty());
}

TEST(ProbeSummaryTest, QuantilesAndCensoredRamps) {
  EXPECT_DOUBLE_EQ(Quantile({3, 1, 2}, 0.5), 2);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4, 5}, 0.25), 2);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  GraspProbe a;
  a.feasible = true;
  for (double v : {1.0, 2.0, 3.0}) {
    RampResult r;
    r.axis = 1;
    r.turned = v < 3;
    r.trigger = v < 3 ? "rotated" : "cap";
    r.onset_Nm = v;
    a.ramps.push_back(r);
  }
  RampResult broken;
  broken.axis = 1;
  broken.trigger = "sim_error";
  a.ramps.push_back(broken);
  RampResult slipped = broken;
  slipped.trigger = "slipped";
  a.ramps.push_back(slipped);
  GraspProbe infeasible;  // not counted
  infeasible.ramps.push_back(a.ramps[0]);
  const auto s = SummarizeProbes({a, infeasible});
  EXPECT_EQ(s[1].n, 3);
  EXPECT_EQ(s[1].censored, 1);
  EXPECT_EQ(s[1].excluded, 2);
  EXPECT_DOUBLE_EQ(s[1].median_Nm, 2);
  EXPECT_DOUBLE_EQ(s[1].min_Nm, 1);
  EXPECT_DOUBLE_EQ(s[1].max_Nm, 3);
  EXPECT_EQ(s[0].n, 0);
  EXPECT_TRUE(std::isnan(s[0].median_Nm));
}

TEST(ProbeJsonTest, RoundTripsAndNamesBadFields) {
  GraspProbe p;
  p.object = "box";
  p.grasp_id = "g1";
  p.feasible = true;
  p.opening_m = 0.04;
  RampResult r;
  r.axis = 2;
  r.sign = -1;
  r.turned = true;
  r.trigger = "rotated";
  r.onset_Nm = 5.25;
  r.tau_G = Eigen::Vector3d(0.1, 0.0, -5.25);
  p.ramps.push_back(r);
  const GraspProbe q = GraspProbeFromJson(GraspProbeToJson(p), "test");
  EXPECT_EQ(q.grasp_id, "g1");
  ASSERT_EQ(q.ramps.size(), 1u);
  EXPECT_EQ(q.ramps[0].axis, 2);
  EXPECT_EQ(q.ramps[0].sign, -1);
  EXPECT_DOUBLE_EQ(q.ramps[0].onset_Nm, 5.25);
  EXPECT_EQ(q.ramps[0].tau_G, r.tau_G);

  nlohmann::json bad = GraspProbeToJson(p);
  bad["ramps"][0]["axis"] = "w";
  try {
    GraspProbeFromJson(bad, "probe.jsonl: line 3");
    FAIL() << "expected an InputError";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("probe.jsonl: line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("axis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ProbeParamsFromJson({{"axes", nlohmann::json::array()}}, "p.json"), std::exception);
  EXPECT_THROW(ProbeParamsFromJson({{"axes", {"q"}}}, "p.json"), std::exception);
  EXPECT_THROW(ProbeParamsFromJson({{"no_such", 1}}, "p.json"), std::exception);
  const ProbeParams pp = ProbeParamsFromJson({{"axes", {"y"}}, {"both_signs", false}}, "p.json");
  EXPECT_FALSE(pp.axes[0]);
  EXPECT_TRUE(pp.axes[1]);
  EXPECT_FALSE(pp.both_signs);
}

}  // namespace
}  // namespace graspscore

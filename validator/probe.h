// The torque probe (DESIGN.md "Probe and calibration"): the simulated gripper's true
// per-axis torque limits, measured with the same failure criterion as every rollout.
//
// A grasp is prepared as for a rollout (approach, close, settle); then, for each axis of G
// and sign, the `critical` test's couple ramp runs from that state: the table goes away,
// the object's weight comes onto the grasp (gravity on, held as in a lift), and a couple
// about the axis grows exponentially from 0.02 N·m up to 12 N·m (ValidatorParams
// critical_*: a quick search to 1° of turn, then a slow ramp from 80 % of that load) until
// the object has turned rotated_rad (5°) in the fingers relative to where it sat after
// closing, or slips or drops. The limit of that axis and
// sign is |τ_G,i| about the pivot at onset: the couple plus the gravity torque.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "analyzer/grasp.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "mjcf/scene.h"
#include "validator/params.h"
#include "validator/rollout.h"

namespace graspscore {

// Which ramps the probe runs.
struct ProbeParams {
  std::array<bool, 3> axes{true, true, true};  // probe G's x, y, z
  bool both_signs = true;                      // + and − about each axis (else + only)
};

// Reads ProbeParams from JSON ("axes": ["x", "y", "z"], "both_signs"); unknown fields and
// bad values are InputErrors naming `where`.
ProbeParams ProbeParamsFromJson(const nlohmann::json& j, const std::string& where);

// ProbeParams as JSON.
nlohmann::json ProbeParamsToJson(const ProbeParams& p);

// Checks that some axis is probed; throws InputError naming `where`.
void CheckProbeParams(const ProbeParams& p, const std::string& where);

// One couple ramp about one axis and sign.
struct RampResult {
  int axis = 0;                  // 0, 1, 2: G's x, y, z
  int sign = 1;                  // +1 or −1
  bool turned = false;           // rotated below the ramp's maximum
  std::string trigger;           // "rotated" | "slipped" | "dropped" | "cap" | "below" | "sim_error"
  std::string reason;
  double onset_Nm = 0;           // |τ_G,axis| about the pivot at onset (at the cap when held) [N·m]
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // the whole torque at onset [N·m]
  int steps = 0;                 // simulation steps of the ramp (load transfer included)
};

// The probe of one grasp: its ramps in the order x+, x−, y+, y−, z+, z− (axes and signs
// not probed left out).
struct GraspProbe {
  std::string object;
  std::string grasp_id;
  bool feasible = false;         // Prepare grasped the object
  Outcome outcome = Outcome::kStable;  // kInfeasible / kSimError when not feasible
  std::string reason;
  double opening_m = 0;          // finger opening after closing [m]
  std::vector<RampResult> ramps;
  double wall_ms = 0;            // [ms] (not deterministic)
};

// The RampResult of a critical couple ramp's result.
RampResult RampOf(const RolloutResult& r);

// Probes one grasp with `runner`: Prepare, then every ramp from the prepared state (the
// runner's parameters decide how: ProbeGrasps sets critical_constant_loads = false).
// Deterministic for a seed (the seed drives the validator's optional pose noise).
GraspProbe ProbeGrasp(RolloutRunner& runner, const Scene& scene, const Grasp& grasp,
                      const ProbeParams& params, std::uint64_t seed = 0);

// Probes grasps on threads (one RolloutRunner each); `sink` receives the results in input
// order on the calling thread, whatever the thread count. Grasps whose ids are in `skip`
// are not probed (resume).
void ProbeGrasps(const Scene& scene, const ValidatorParams& validator, const ProbeParams& params,
                 const std::vector<Grasp>& grasps, int threads, std::uint64_t seed,
                 const std::vector<std::string>& skip,
                 const std::function<void(const GraspProbe&)>& sink);

// Spread of the onset torques of one axis.
struct AxisSummary {
  int n = 0;                     // ramps counted (rotated or held at the cap)
  int censored = 0;              // of n: held to the cap (counted at the cap)
  int excluded = 0;              // slipped, dropped, failed before the ramp, or sim_error
  double median_Nm = 0, min_Nm = 0, max_Nm = 0, q1_Nm = 0, q3_Nm = 0;  // [N·m]
};

// Per-axis summary over every ramp of the given probes (objects, grasps and signs pooled).
// Ramps held to the cap count at the cap, so the median is a lower bound when more than
// half are censored.
std::array<AxisSummary, 3> SummarizeProbes(const std::vector<GraspProbe>& probes);

// The medians of a summary [N·m].
Eigen::Vector3d SummaryMedians(const std::array<AxisSummary, 3>& summary);

// Quantile q ∈ [0, 1] of values (linear interpolation between order statistics); NaN if
// empty.
double Quantile(std::vector<double> values, double q);

// {schema: "graspscore.probe/1", object, grasp_id, feasible, ..., ramps: [...]} (one line of
// a probe JSON-lines file).
nlohmann::json GraspProbeToJson(const GraspProbe& p);

// Reads a GraspProbeToJson document back; errors name `where`.
GraspProbe GraspProbeFromJson(const nlohmann::json& j, const std::string& where);

// {x: {n, censored, excluded, median_Nm, ...}, y: ..., z: ...}.
nlohmann::json ProbeSummaryToJson(const std::array<AxisSummary, 3>& summary);

// The probe report (graspscore.probe_report/1): the gripper's name and grip force, the
// scene options (pad model), the ramps' parameters, the per-axis summary over all probes
// ("summary", with "tau_max_Nm" its medians), the summary of each object ("by_object"),
// and every grasp's probe ("probes").
nlohmann::json ProbeReportToJson(const std::vector<GraspProbe>& probes, const GripperSpec& gripper,
                                 const SceneOptions& scene, const ValidatorParams& validator,
                                 const ProbeParams& params);

// A box for probing: `width_m` along O's y (the closing axis of ProbeBoxGrasp), 0.04 m
// along x (more than the pad's height) and 0.06 m tall (z, about the pad's length), 0.2 kg,
// uniform, with the given pad friction, resting on the table; named "box_w<mm>".
ObjectModel ProbeBox(double width_m, double friction);

// The grasp of a ProbeBox: from above (approach down), closing along O's y, the grasp
// centre on the box's vertical axis 0.034 m above the table: the fingertips clear the table
// by 3 mm, the palm clears the box's top by 6 mm, and each pad lies on a face of the box
// over 0.057 m of its 0.060 m length and its whole height.
Grasp ProbeBoxGrasp(double width_m);

}  // namespace graspscore

// The torque probe (DESIGN.md "Probe and calibration"): with a grasped object, gravity off
// and the table removed, a pure torque about one gripper axis ramps up slowly until the
// object turns in the fingers; the torque at that onset is the simulated gripper's τmax
// for that axis and grasp.
//
// One ramp: restore the grasped state (RolloutRunner::Prepare: approach, close, settle),
// move the table away, cancel the object's weight with xfrc_applied at its CoM, let things
// relax for relax_time_s and take the reference X_GO_ref. Then apply a couple about G's
// axis i, expressed in the world at every step (R_WG of the current step, so that the axis
// follows the hand), as xfrc_applied torque on the object with no net force: a couple is
// the same about every point, so this is the torque about the grasp centre, and the CoM
// is not pushed. Its magnitude grows exponentially, τ(t) = ramp_start_Nm · exp(t / T) with
// T = ramp_time_constant_s, so that the ramp is equally slow relative to every limit: its
// rate at a torque τ is τ / T [N·m/s] (0.1 N·m/s at 0.1 N·m, 5 N·m/s at 5 N·m for
// T = 1 s), and each onset is reached after T·ln(τ_onset / ramp_start_Nm) seconds. ΔR is
// the rotation angle of X_GO relative to X_GO_ref. The onset is the first of
//   - ΔR > onset_rad ("angle"), or the object's angular speed in G, averaged over
//     speed_window_s, > onset_speed_radps ("speed"): the object turns in the fingers;
//     τ at onset is the applied torque at that step (for "speed", at the start of the
//     averaging window);
//   - |τ| reaches max_torque_Nm ("cap"): no onset below the cap (a lower bound);
//   - a MuJoCo warning or a non-finite state ("sim_error").
// After the onset the ramp goes on until ΔR has crossed every one of report_angles_rad
// (or the cap), recording the torque at each crossing (the τ–ΔR curve), so that the
// sensitivity to the onset angle can be read off.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/grasp.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "mjcf/scene.h"
#include "validator/params.h"
#include "validator/rollout.h"

namespace graspscore {

// Parameters of the probe's torque ramps.
struct ProbeParams {
  double ramp_start_Nm = 0.01;        // torque at the start of the ramp [N·m]
  double ramp_time_constant_s = 1.0;  // T: the torque grows by a factor e every T [s]
  double max_torque_Nm = 15.0;        // the ramp ends here without an onset [N·m]
  double relax_time_s = 0.1;          // gravity off, table away: wait before the ramp [s]
  double onset_rad = 1 * kDegree;     // the object turned: ΔR beyond this [rad]
  double onset_speed_radps = 1.0;     // ... or its angular speed in G beyond this [rad/s]
  double speed_window_s = 0.02;       // angular speed averaged over this window [s]
  std::vector<double> report_angles_rad{0.5 * kDegree, 1 * kDegree, 2 * kDegree, 5 * kDegree};
  std::array<bool, 3> axes{true, true, true};  // probe G's x, y, z
  bool both_signs = true;             // + and − about each axis (else + only)
};

// Reads ProbeParams from JSON (fields as in the struct, all optional; "axes" as a list of
// "x", "y", "z"); unknown fields and bad values are InputErrors naming `where`.
ProbeParams ProbeParamsFromJson(const nlohmann::json& j, const std::string& where);

// ProbeParams as JSON (every field).
nlohmann::json ProbeParamsToJson(const ProbeParams& p);

// Checks ranges; throws InputError naming `where`.
void CheckProbeParams(const ProbeParams& p, const std::string& where);

// One ramp about one axis and sign.
struct RampResult {
  int axis = 0;                  // 0, 1, 2: G's x, y, z
  int sign = 1;                  // +1 or −1
  bool turned = false;           // an onset was found below max_torque_Nm
  std::string trigger;           // "angle" | "speed" | "cap" | "sim_error"
  std::string reason;            // MuJoCo's message for sim_error
  double onset_Nm = 0;           // |τ| at onset (max_torque_Nm at the cap) [N·m]
  double onset_s = 0;            // ramp time at onset [s]
  double rate_Nm_per_s = 0;      // growth of the torque at onset, onset_Nm / T [N·m/s]
  double rotation_rad = 0;       // ΔR at onset [rad]
  double slip_m = 0;             // translation of the grasp point in G at onset [m]
  std::vector<std::optional<double>> tau_at_angle_Nm;  // |τ| when ΔR first crossed each
                                                        // report angle (none: never) [N·m]
  int steps = 0;                 // simulation steps of the ramp (relaxation included)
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

// Probes one grasp with `runner` (whose scene it uses): Prepare, then every ramp from the
// prepared state. Deterministic for a seed (the seed drives the validator's optional pose
// noise, as in rollouts).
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
  int n = 0;                     // ramps counted (feasible, no sim_error)
  int censored = 0;              // of n: no onset below the cap (counted at the cap)
  double median_Nm = 0, min_Nm = 0, max_Nm = 0, q1_Nm = 0, q3_Nm = 0;  // [N·m]
};

// Per-axis summary over every ramp of the given probes (objects, grasps and signs pooled).
// Censored ramps count at the cap, so the median is a lower bound when more than half
// are censored.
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

// Reads a probe JSON-lines file (GraspProbeToJson per line). A last line cut short by a
// killed run is removed from the file. A missing file gives no probes.
std::vector<GraspProbe> ReadProbeLines(const std::string& path);

// {x: {n, censored, median_Nm, ...}, y: ..., z: ...}.
nlohmann::json ProbeSummaryToJson(const std::array<AxisSummary, 3>& summary);

// The probe report (graspscore.probe_report/1): the gripper's name and grip force, the
// scene options (pad model), the probe parameters, the per-axis summary over all probes
// ("summary", with "tau_max_Nm" its medians), the summary of each object ("by_object"),
// and every grasp's probe ("probes").
nlohmann::json ProbeReportToJson(const std::vector<GraspProbe>& probes, const GripperSpec& gripper,
                                 const SceneOptions& scene, const ProbeParams& params);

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

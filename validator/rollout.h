// MuJoCo rollouts of one grasp: approach, close, settle, then one test (lift, hold, slide θ),
// with the metrics and outcome of DESIGN.md "Rollout protocols".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analyzer/agreement.h"    // Outcome, OutcomeName (shared with the calibration)
#include "analyzer/calibration.h"  // TestKind, TestKindName
#include "analyzer/grasp.h"
#include "analyzer/pose.h"
#include "mjcf/mj_util.h"
#include "mjcf/scene.h"
#include "validator/params.h"

namespace graspscore {

// One test to run on a grasp; slides carry their direction θ_k = 2πk/K in the world frame.
struct TestSpec {
  TestKind kind = TestKind::kLift;
  int direction_index = -1;   // k (slides only)
  int directions = 0;         // K (slides only)
  double direction_rad = 0;   // θ_k = 2πk/K [rad] (slides only)
};

// The tests of a run in their canonical order: lift, hold, then slides k = 0..K−1.
std::vector<TestSpec> MakeTests(bool lift, bool hold, bool slide, int slide_directions);

// Contact facts of a rollout.
struct ContactFlags {
  bool pad_plus_end = false;   // the +y finger (pad or finger body) touches the object at the end
  bool pad_minus_end = false;  // the −y finger touches the object at the end
  bool lost_pad = false;       // some finger lost the object during the test
  bool palm = false;           // the object touched the palm during the test
  bool gripper_table = false;  // the gripper touched the table during the test
};

// Result of one rollout.
struct RolloutResult {
  std::string grasp_id;
  TestSpec test;
  Outcome outcome = Outcome::kSimError;
  std::string reason;            // why infeasible / sim_error, or what decided the outcome
  double rotation_rad = 0;       // ΔR between X_GO_ref and X_GO at the end [rad]
  double max_rotation_rad = 0;   // max ΔR over the test [rad]
  double slip_m = 0;             // slip of the grasp point in G at the end [m]
  double max_slip_m = 0;         // max slip over the test [m]
  double stability = 0;          // 1/ΔR (thesis), 0 if dropped or not run [1/rad]
  double decided_at_s = -1;      // test time at which the outcome was decided (-1: at the end) [s]
  int steps = 0;                 // simulation steps of the test phase
  int pre_steps = 0;             // steps of approach + close + settle (shared by a grasp's tests)
  double opening_m = 0;          // finger opening when X_GO_ref was taken [m]
  ContactFlags contacts;
  double wall_ms = 0;            // wall time of the test phase [ms] (not deterministic)
};

// The state after approach, close and settle, from which every test of a grasp starts.
struct PreparedGrasp {
  std::string grasp_id;
  bool feasible = false;
  Outcome outcome = Outcome::kStable;  // kInfeasible or kSimError when not feasible
  std::string reason;
  Pose X_WG = Pose::Identity();        // commanded grasp pose (noise included)
  Pose X_GO_ref = Pose::Identity();    // object in G after settling
  double opening_m = 0;
  int pre_steps = 0;
  double wall_ms = 0;
};

// Runs rollouts on one scene. Owns its mjData (one per thread); the scene's model is shared
// and never written. Not thread-safe itself: use one per thread.
class RolloutRunner {
 public:
  RolloutRunner(const Scene& scene, const ValidatorParams& params);

  // Checks feasibility, then approaches, closes and settles on the grasp; keeps the state for
  // Run. `seed` drives the optional pose noise.
  PreparedGrasp Prepare(const Grasp& grasp, std::uint64_t seed);

  // Runs one test from the state of the last Prepare (which must be `prepared`).
  RolloutResult Run(const PreparedGrasp& prepared, const TestSpec& test);

  // Checks a gripper pose at an opening for penetration of the table or the object; returns
  // "" when clear, else a reason ("gripper_penetrates_table", ...). The object is at rest.
  std::string CheckPose(const Pose& X_WG, double opening_m);

  // Simulation steps taken by this runner so far (all phases).
  std::int64_t total_steps() const { return total_steps_; }

  mjData* data() { return d_.get(); }

 private:
  void Step();
  bool PadContacts(bool* plus, bool* minus, bool* palm, bool* table) const;

  const Scene& scene_;
  ValidatorParams p_;
  // The simulation state after Prepare; every test restores it (mj_step depends on nothing
  // else of mjData).
  struct State {
    std::vector<double> qpos, qvel, act, ctrl, qacc_warmstart, mocap_pos, mocap_quat, xfrc;
    double time = 0;
  };
  void Save(State& s) const;
  void Restore(const State& s);

  DataPtr d_;
  State snapshot_;
  std::string snapshot_grasp_;
  std::vector<unsigned char> role_;  // per geom: what it is in contact scans
  std::int64_t total_steps_ = 0;
};

// Prepares a grasp and runs the given tests on it (a convenience over RolloutRunner).
std::vector<RolloutResult> ValidateGrasp(const Scene& scene, const ValidatorParams& params,
                                         const Grasp& grasp, const std::vector<TestSpec>& tests,
                                         std::uint64_t seed = 0);

}  // namespace graspscore

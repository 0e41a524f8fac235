// One trial of the thesis-table experiment: the object placed in its cluttered scene (with a
// seeded perturbation), a plan (baseline or ours), and its execution in MuJoCo: grasp, lift,
// table away, 5 s hold (RolloutRunner::LiftAndHold), after a slide and a regrasp when ours needs one.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "analyzer/gripper.h"
#include "experiments/thesis_table/planner.h"
#include "experiments/thesis_table/scenes.h"
#include "mjcf/scene.h"
#include "validator/params.h"
#include "validator/rollout.h"

namespace graspscore {

enum class PickMethod {
  kBaseline,  // the proposer's best-scored reachable grasp, lifted directly
  kOurs,      // the analyzer's best stable lift grasp; a slide first when none is reachable
};

// "baseline", "ours".
const char* PickMethodName(PickMethod m);

// How a trial perturbs its scene and its grasps, uniformly within these bounds. A perturbed
// grasp pose that the planner's collision check refuses is drawn again (up to 50 times, then
// the planned pose is executed): the executed pose is always one the planner would accept.
struct TrialTolerances {
  double placement_m = 0.003;       // the object moves by up to this along x and y [m]
  double placement_rad = 0.026;     // ... and turns by up to this about the vertical (1.5°) [rad]
  double pose_noise_m = 0.001;      // the grasp moves by up to this along each axis of G [m]
  double pose_noise_rad = 0.0175;   // ... and turns by up to this about a random axis (1°) [rad]
};

// Everything a trial needs besides its scene.
struct TrialSetup {
  GripperSpec gripper = DefaultGripperSpec();
  SceneOptions scene;
  ValidatorParams validator;         // stop_when_decided is turned off: every trial runs in full
  PlannerOptions planner;
  TrialTolerances tolerances;
  std::uint64_t seed = 1;
};

// What one trial did and how it ended.
struct TrialResult {
  std::string object;
  int scene = 0;
  PickMethod method = PickMethod::kBaseline;
  int trial = 0;
  std::uint64_t seed = 0;             // this trial's seed (placement and pose noise)
  Eigen::Vector3d placement = Eigen::Vector3d::Zero();  // dx [m], dy [m], yaw [rad]
  bool planned = false;               // a grasp (and, when needed, a slide) was found
  std::string plan_note;              // why not, or what the plan was
  // The slide (ours only, when no stable lift grasp was reachable where the object lay).
  bool slid = false;
  std::string slide_grasp;
  Eigen::Vector3d slide_offset_W = Eigen::Vector3d::Zero();  // [m]
  Outcome slide_outcome = Outcome::kStable;
  double slide_rotation_rad = 0;      // ΔR in the hand over the slide [rad]
  double slide_moved_m = 0;           // how far the object's CoM moved, slide and release [m]
  // The pick.
  std::string grasp;                  // the lifted grasp's id
  double lift_margin = 0;             // its analysed lift margin [-]
  bool predicted_stable = false;      // the analyzer's lift class for it
  RolloutResult pick;                 // grasp, lift, table away, hold (as the validator measures)
  double stability = 0;               // 1/ΔR [1/rad], 0 when not held at the end
  bool held = false;                  // the object is in the hand at the end
};

// Called at the trial's key moments with the simulation state (for filmstrips).
using TrialMoment = std::function<void(const std::string& label, const Scene& scene, mjData* d)>;

// Runs trial `trial` (0-based) of a method on a scene.
TrialResult RunTrial(const ClutterScene& scene, PickMethod method, int trial, const TrialSetup& setup,
                     const TrialMoment& moment = {});

// The trial as one JSON line.
nlohmann::json TrialToJson(const TrialResult& t);

}  // namespace graspscore

// The calibration experiment (`graspscore experiment calibration`): on the built-in
// objects, propose grasps, analyse them with the thesis' torque model, validate them with
// MuJoCo rollouts (lift, hold, K slides), probe the simulated gripper's τmax on the same
// grasps, fit τmax and the margin threshold on folds of objects, and compare the held-out
// agreement before and after the fit, and the fitted τmax with the probed one.
//
// Besides the fit on all tests (the calibration's objective), the report holds diagnostics
// of what the torque model misses: the agreement of the probed limits (one per axis, and
// each grasp's own), a fit on the lift and hold tests alone, and for slides the wedge
// condition μ_t·h > r (h: height of the grasp centre above the table, r: how far the
// object's support on the table reaches ahead of the grasp centre along the slide): an
// object clamped that high above its base tilts its leading edge into the table when
// dragged, the table's normal force grows beyond m·g, and with it the friction.
//
// Files under the output folder DIR:
//   experiment.json           the settings of the run (a rerun into DIR must match them)
//   objects/<name>/grasps.json, analysis.json
//   objects/<name>/rollouts.jsonl   graspscore.rollout/1, one line per finished rollout
//   objects/<name>/probe.jsonl      graspscore.probe/1, one line per probed grasp
//   limits.json               graspscore.limits/1 of the fit on all objects
//   calibration.json          the figures (graspscore.experiment.calibration/1)
//   calibration.md            the same as a Markdown table, with what a missed target means
// Every rollout and probe is written as soon as it is finished; a rerun with the same
// settings skips what is already on disk, so a killed run loses nothing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/calibration.h"
#include "analyzer/gripper.h"
#include "mjcf/scene.h"
#include "validator/params.h"
#include "validator/probe.h"

namespace graspscore {

// The thesis-order limits the fit starts from unless told otherwise: hand-set, most about z,
// least about the closing axis y, and independent of the probe [N·m].
inline const Eigen::Vector3d kThesisOrderTauMax_Nm{0.5, 0.1, 1.0};

struct CalibrationExperimentOptions {
  std::string out_dir;                  // DIR
  std::vector<std::string> objects;     // built-in names or object files (default: all built-ins)
  int count = 40;                       // grasps proposed per object [-]
  int threads = 2;                      // worker threads (results do not depend on it)
  std::uint64_t seed = 1;               // proposer and rollout seed
  int slide_directions = 8;             // K slide rollouts per grasp, θ_k = 2πk/K
  int folds = 4;                        // k of the k-fold validation by object
  double recall_floor = 0.5;            // margin threshold fit: least recall of stable
  std::optional<GripperSpec> gripper;   // the gripper (default: DefaultGripperSpec()); its
                                        // τmax is what the analyses are written with, the fit
                                        // starts from `prior`
  std::optional<Limits> prior;          // the fit's start (default: kThesisOrderTauMax_Nm and
                                        // the gripper's margin threshold)
  std::string prior_source;             // where the prior came from (for the reports)
  SceneOptions scene;                   // pad model, table friction, time step
  ValidatorParams validator;            // rollout protocols
  ProbeParams probe;                    // torque ramps
  std::string command;                  // the command line, for the reports
  // Progress ("[2/12] pan: rollouts 120/160, 14 s"), often; called on the calling thread.
  std::function<void(const std::string&)> progress;
  // One line per finished object; called on the calling thread.
  std::function<void(const std::string&)> log;
};

// Runs the experiment and writes the files above; returns calibration.json's document.
// Throws InputError when DIR holds a run with other settings (naming experiment.json and
// the first setting that differs).
nlohmann::json RunCalibrationExperiment(const CalibrationExperimentOptions& options);

// The Markdown report (calibration.md) of a calibration.json document.
std::string CalibrationMarkdown(const nlohmann::json& result);

}  // namespace graspscore

// The CoM estimator experiments (issue 15): `graspscore experiment com-train` trains the learned
// estimator on clouds of generated objects; `graspscore experiment com` measures the trivial,
// geometric and learned estimators on held-out objects (the built-ins and the shared YCB
// objects) side by side. Files:
//   com-train: DIR/com_samples.npy, com_samples.json (the clouds, reused when the settings
//              match), DIR/com_net.pt (the weights), DIR/com_train.json (settings, losses)
//   com:       DIR/com.json {"estimators": {name: {mean_error_m, p90_error_m, by_object}}, "default"}
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "analyzer/object.h"
#include "learned/com_net.h"
#include "renders/observe.h"

namespace graspscore {

// A cloud of an object at rest and its true CoM, both in W.
struct ObservedCloud {
  std::vector<Eigen::Vector3d> cloud_W;
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();
  bool settled = false;  // the object came to rest in the scene
};

// Settles the object in the scene of mjcf/ (Fetch hand out of sight) and observes it.
ObservedCloud ObserveAtRest(const ObjectModel& object, const ObserveOptions& options, RenderContext* context = nullptr);

struct ComTrainOptions {
  std::string out_dir;
  int objects = 4000;         // generated objects (the shipped weights' number)
  int observations = 2;       // clouds per object, each from its own cameras
  int points = 1024;          // points kept per cloud (drawn with the seed)
  ObserveOptions observe;     // views 5; seed replaced per cloud
  std::uint64_t seed = 1;     // objects, cameras and training
  int threads = 2;            // cloud generation (training is one thread: the same weights)
  ComNetTrainOptions train;
  std::function<void(const std::string&)> log;
};

// Generates (or reuses) the clouds, trains, writes the files above; returns com_train.json's document.
nlohmann::json RunComTrain(const ComTrainOptions& options);

struct ComExperimentOptions {
  std::string out_dir;
  std::vector<std::string> objects;  // built-in names, object or URDF files, "shared-ycb"; default: built-ins + shared-ycb
  ObserveOptions observe;            // views 5, seed 1
  std::string weights;               // default DefaultComNetPath()
  int threads = 2;
  // Rollouts of the grasps recommended with the default estimator's CoM (σ its error on the
  // other objects), with the same estimate taken as certain (σ = 0) and with the true CoM, on the
  // objects named here ("builtins": the 12 built-ins; "all"; "none").
  std::string rollouts = "builtins";
  int count = 40;                    // grasps proposed per object
  int slide_directions = 8;          // of the analysis and the slide rollouts
  int com_samples = 64;
  double min_probability = 0.9;
  std::string command;               // for com.json
  std::function<void(const std::string&)> log;
};

// Observes every object, estimates its CoM three ways, rolls out the recommended grasps, writes
// DIR/com.json (and DIR/com_estimators.json, the measured errors analyze --cloud ships with)
// and returns com.json's document.
nlohmann::json RunComExperiment(const ComExperimentOptions& options);

}  // namespace graspscore

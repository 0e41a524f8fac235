// The CoM estimators by name (trivial, geometric, learned), and the errors `graspscore
// experiment com` measured for them on the held-out objects (learned/com_estimators.json):
// what `analyze --cloud` estimates with and how much it doubts the estimate.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/pose.h"

namespace graspscore {

// "trivial", "geometric", "learned".
const std::vector<std::string>& ComEstimatorNames();

struct ComEstimatorError {
  double mean_error_m = 0.0;
  double p90_error_m = 0.0;
  double sigma_m = 0.0;  // per axis, isotropic: the RMS error / √3 [m]
};

struct ComEstimators {
  std::string default_name = "learned";
  std::map<std::string, ComEstimatorError> errors;
  std::string measured_by;  // the command that measured them
};

// The shipped measurements: DataDir()/learned/com_estimators.json.
ComEstimators ShippedComEstimators();

// graspscore.com_estimators/1 from a com.json document of `graspscore experiment com`.
nlohmann::json ComEstimatorsJson(const nlohmann::json& com, const std::string& command);

// The estimate of `name` for a cloud in W (table at z = 0). InputError for an unknown name
// (listing the known ones) and for clouds the estimator refuses; `weights` for the learned one
// (default: DefaultComNetPath()).
Eigen::Vector3d EstimateCom(const std::string& name, const std::vector<Eigen::Vector3d>& cloud_W,
                            const std::string& where, const std::string& weights = "");

// What `analyze --cloud` is given.
struct CloudComArgs {
  std::string cloud;        // .ply, .npy or .npz in W (table at z = 0)
  std::string estimator;    // default: the shipped default
  std::string weights;      // the learned estimator's; default DefaultComNetPath()
  std::string views;        // graspscore.observation/1; default: views.json beside the cloud, if there
  std::optional<double> sigma_m;  // default: the estimator's measured σ
  int samples = 64;
  std::uint64_t seed = 1;
  double min_probability = 0.9;
};

// Estimates the CoM from the cloud. When a views file is there, the cloud's W is that of the
// object at the views' X_WO: the estimate (and the views' true CoM) are moved with the object to
// object.X_WO, where the analysis has it. The views file must be of this object resting on the
// table (CheckObservationOfObject) and the cloud on it as seen (CheckCloudOnObject): InputError
// naming the file, the field and the value otherwise.
ComEstimateReport EstimateFromCloud(const CloudComArgs& args, const ObjectModel& object);

}  // namespace graspscore

// The thesis' learned centre-of-mass estimator (issue 15; the thesis, chapter 3.2), in libtorch:
// a PointNet-style network that gives every visible point its own estimate of the object's CoM,
// with "imagined" table points that show it where the support is; the estimates are averaged.
// Analyzer-side: a cloud in W with the table at z = 0, no MuJoCo. learned/README.md has the
// network, its inputs and how it is trained.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace graspscore {

// One training example: the cloud a robot saw of an object at rest and the object's true CoM.
struct ComNetSample {
  std::vector<Eigen::Vector3d> cloud_W;  // object points in W, table at z = 0 [m]
  Eigen::Vector3d com_W = Eigen::Vector3d::Zero();  // [m]
  int group = 0;  // the object it shows: train and validation split by object
};

struct ComNetTrainOptions {
  int epochs = 60;
  int batch = 32;
  double learning_rate = 2e-3;     // Adam, halved every epochs / 4 epochs
  double validation_share = 0.1;   // share of the objects (groups) held out for validation
  std::uint64_t seed = 1;          // weights, batches, rotations and subsamples
  std::function<void(const std::string&)> progress;  // one line per epoch, when set
};

struct ComNetTrainReport {
  std::vector<double> train_loss;         // per epoch: mean dense loss [(m / 0.1 m)²]
  std::vector<double> validation_error_m;  // per epoch: mean CoM error on the validation objects [m]
  double validation_geometric_error_m = 0.0;  // the geometric estimate's there (the network's reference) [m]
  int train_samples = 0;
  int validation_samples = 0;
  int parameters = 0;
};

// Points the network sees: this many of the object's (drawn with a fixed seed), and the
// imagined table's.
inline constexpr int kComNetObjectPoints = 256;
inline constexpr int kComNetTablePoints = 32;

class LearnedComEstimator {
 public:
  // Untrained weights from a seed.
  explicit LearnedComEstimator(std::uint64_t seed = 1);
  // Weights written by Save; InputError naming the file when it is missing or not this network's.
  static LearnedComEstimator Load(const std::string& path);
  static LearnedComEstimator Train(const std::vector<ComNetSample>& samples, const ComNetTrainOptions& options,
                                   ComNetTrainReport* report = nullptr);
  void Save(const std::string& path) const;

  // The CoM estimate in W. InputError (naming `where`) for an empty cloud, a non-finite point or
  // no point above the table.
  Eigen::Vector3d Estimate(const std::vector<Eigen::Vector3d>& cloud_W, const std::string& where) const;

  int Parameters() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

// The shipped weights: DataDir()/learned/com_net.pt.
std::string DefaultComNetPath();

}  // namespace graspscore

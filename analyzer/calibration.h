// Calibration of the gripper's per-axis torque limits τmax and of the ranking margin
// threshold from labelled examples (MuJoCo rollouts or real robot trials), with k-fold
// validation by object. Pure math: no simulator is involved.
//
// Prediction: an example is predicted stable iff |τ_G,i| ≤ τmax_i for i = x, y, z.
// "Stable" is the positive class of every confusion matrix.
//
// Objective for τmax: maximise the balanced accuracy
//   BA = ½ (TP / (TP + FN) + TN / (TN + FP))
// over the pooled training examples (all tests together: one gripper, one τmax). It is
// maximised by greedy coordinate ascent over the three axes: for one axis, with the other
// two held, the examples that pass the other axes are sorted by |τ_i| and every cut between
// neighbouring distinct values is scored exactly (in integers, TP·N − FP·P); each step
// moves the axis whose best cut gains most (a fixed x, y, z order gets stuck when the first
// axis grabs what another axis explains). The best cut of an axis is the median of its tied
// best cuts, and the threshold sits at the geometric midpoint of the gap around the cut
// (the most central value, the largest relative margin to both neighbours). At a local
// optimum every axis is centred so among its ties. Two starts are run, the prior τmax and
// "every axis open" (each τmax_i at the largest |τ_i|), and the better (the prior on a
// tie) is kept. Where the best cut lies above every value (or below every value) the data
// bound τmax_i from one side only: the prior is kept when it lies on that side, else the
// bounding value is used.
//
// Objective for the margin threshold m (recommended iff max_i |τ_i| / τmax_i ≤ m, with the
// fitted τmax): maximise the precision of "recommended" subject to its recall of the
// stable examples ≥ recall_floor; ties go to the largest m (more recommended grasps).
//
// When the labels hold one class only, BA is undefined (NaN, written as null): the fit
// keeps the prior limits and says so in `warnings`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspscore {

// The test an example comes from. Hold (table removed) uses the lift torque: same load.
enum class TestKind { kLift = 0, kHold = 1, kSlide = 2 };
inline constexpr int kNumTestKinds = 3;

// "lift" | "hold" | "slide".
const char* TestKindName(TestKind test);

// The TestKind named by `name`, or nullopt.
std::optional<TestKind> ParseTestKind(std::string_view name);

// One labelled example: the analytic torque of one (grasp, test, slide direction) and
// whether the grasp held in that test.
struct LabelledExample {
  std::string object;                               // fold key: an object is never split
  TestKind test = TestKind::kLift;
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // analytic torque in G [N·m]
  bool stable = false;                              // observed label
  bool slipped = false;  // unstable because the object slipped (outside the torque model)
  std::string grasp_id;                             // for reports
  double direction_deg = 0.0;                       // slide direction θ (slide only) [deg]
};

// Gripper limits as calibrated: τmax and the ranking margin threshold.
struct Limits {
  Eigen::Vector3d tau_max_Nm{1, 1, 1};  // max static torque about G's x, y, z [N·m]
  double margin_threshold = 1.0;        // recommended iff margin ≤ this (unitless)
};

// |τ_G,i| ≤ τmax_i for every axis.
bool PredictStable(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm);

// max_i |τ_G,i| / τmax_i ≤ m, i.e. PredictStable with τmax scaled by m.
bool PredictRecommended(const Eigen::Vector3d& tau_G, const Limits& limits);

// Counts with "stable" as the positive class.
struct ConfusionMatrix {
  int tp = 0;          // predicted stable, observed stable
  int fp = 0;          // predicted stable, observed unstable
  int tn = 0;          // predicted unstable, observed unstable
  int fn = 0;          // predicted unstable, observed stable
  int fp_slipped = 0;  // of fp: the object slipped (no torque limit can predict it)

  // Counts one example.
  void Add(bool predicted_stable, const LabelledExample& e);
  ConfusionMatrix& operator+=(const ConfusionMatrix& o);
  int Total() const { return tp + fp + tn + fn; }
};

// ½ (TP/(TP+FN) + TN/(TN+FP)); NaN when either class is absent.
double BalancedAccuracy(const ConfusionMatrix& c);

// TP/(TP+FP); NaN when nothing is predicted stable.
double PrecisionStable(const ConfusionMatrix& c);

// TP/(TP+FN); NaN when no example is stable.
double RecallStable(const ConfusionMatrix& c);

// Agreement of predictions with labels: pooled, per test kind and per object.
struct AgreementReport {
  ConfusionMatrix all;
  std::array<ConfusionMatrix, kNumTestKinds> by_test;  // indexed by TestKind
  std::map<std::string, ConfusionMatrix> by_object;

  // Counts one example.
  void Add(bool predicted_stable, const LabelledExample& e);
};

// Agreement of "stable iff |τ_i| ≤ τmax_i" with the labels.
AgreementReport Agreement(const std::vector<LabelledExample>& examples,
                          const Eigen::Vector3d& tau_max_Nm);

// Agreement of "recommended iff margin ≤ m" with the labels (its precision is the
// precision of recommended grasps).
AgreementReport AgreementRecommended(const std::vector<LabelledExample>& examples,
                                     const Limits& limits);

struct CalibrationParams {
  int folds = 5;              // k of k-fold by object (capped at the number of objects)
  int max_steps = 100;        // coordinate-ascent steps per start
  double recall_floor = 0.5;  // margin threshold: recall of stable examples ≥ this [0, 1]
};

// What the data say about one axis of the fit.
struct AxisFit {
  double lower_Nm = 0.0;  // largest |τ_i| admitted below the threshold (0 if none)
  std::optional<double> upper_Nm;  // smallest |τ_i| rejected above it; none if unbounded
  bool kept_prior = false;         // the data did not contradict the prior on this axis
};

// A fit of τmax and m to labelled examples.
struct FitResult {
  Limits limits;
  std::array<AxisFit, 3> axes;
  double balanced_accuracy = 0.0;  // training BA at the fitted τmax; NaN for one class
  int steps = 0;                   // coordinate-ascent steps of the winning start
  std::vector<std::string> warnings;
};

// Fits τmax (max balanced accuracy) and m (max precision subject to the recall floor),
// starting from `prior`; see the header comment for the algorithm and tie-breaking.
FitResult FitLimits(const std::vector<LabelledExample>& examples, const Limits& prior,
                    const CalibrationParams& params);

// Fits only m for given τmax: precision of margin ≤ m maximised subject to recall ≥
// recall_floor; `prior_threshold` is kept when no example is stable or the best cut is
// above every margin and the prior is too.
double FitMarginThreshold(const std::vector<LabelledExample>& examples,
                          const Eigen::Vector3d& tau_max_Nm, double prior_threshold,
                          double recall_floor);

// Fold of each object: names sorted, assigned round-robin to min(folds, #objects) folds.
std::map<std::string, int> AssignFolds(const std::vector<LabelledExample>& examples, int folds);

// One fold of a cross-validation.
struct FoldResult {
  std::vector<std::string> held_out_objects;
  FitResult fit;  // fitted on the other folds
};

// k-fold validation by object: pooled held-out agreement of the prior and of the fits.
struct CrossValidation {
  int folds = 0;  // 0 when fewer than two objects (no held-out figures)
  std::vector<FoldResult> per_fold;
  AgreementReport before;              // held-out, prior τmax
  AgreementReport after;               // held-out, each fold's fitted τmax
  AgreementReport before_recommended;  // held-out, prior τmax and m
  AgreementReport after_recommended;   // held-out, fitted τmax and m
  std::vector<std::string> warnings;
};

// Runs k-fold validation by object (folds from AssignFolds).
CrossValidation CrossValidate(const std::vector<LabelledExample>& examples, const Limits& prior,
                              const CalibrationParams& params);

// A full calibration: the final fit on all examples and its cross-validation.
struct Calibration {
  Limits prior;
  CalibrationParams params;
  FitResult fit;                        // on all examples: the limits to ship
  CrossValidation cross_validation;
  AgreementReport prior_agreement;      // in-sample, prior τmax
  AgreementReport fitted_agreement;     // in-sample, fitted τmax
  AgreementReport prior_recommended;    // in-sample, prior τmax and m
  AgreementReport fitted_recommended;   // in-sample, fitted τmax and m
  std::array<int, kNumTestKinds> n_examples{};  // by TestKind
  int n_objects = 0;
};

// Fits on all examples and cross-validates. Throws InputError when there are no examples.
Calibration Calibrate(const std::vector<LabelledExample>& examples, const Limits& prior,
                      const CalibrationParams& params);

// {tp, fp, tn, fn, fp_slipped, n, balanced_accuracy, precision_stable, recall_stable};
// undefined ratios are null.
nlohmann::json ConfusionToJson(const ConfusionMatrix& c);

// {all, lift, hold, slide, by_object: {name: ...}} of ConfusionToJson.
nlohmann::json AgreementToJson(const AgreementReport& r);

// The "fitted" section of a graspscore.limits/1 file: objectives, example counts, folds,
// held-out and in-sample agreement, warnings.
nlohmann::json CalibrationToJson(const Calibration& c);

// A complete graspscore.limits/1 document (readable by ApplyLimits).
nlohmann::json LimitsToJson(const Calibration& c, const std::string& source);

}  // namespace graspscore

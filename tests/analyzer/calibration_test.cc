#include "analyzer/calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "analyzer/error.h"
#include "analyzer/gripper.h"
#include "analyzer/json_util.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

const Eigen::Vector3d kTrueTauMax(0.4, 0.08, 0.9);

// Examples on `objects` objects with |τ_i| uniform in [0, 1.5 τmax_i] and random signs,
// labelled by the true limits; a fraction `noise` of the labels is flipped.
std::vector<LabelledExample> Synthetic(std::mt19937_64& rng, int objects, int per_object,
                                       double noise) {
  std::uniform_real_distribution<double> u(0.0, 1.5);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::vector<LabelledExample> out;
  for (int o = 0; o < objects; ++o)
    for (int i = 0; i < per_object; ++i) {
      LabelledExample e;
      e.object = "object_" + std::to_string(o);
      e.test = static_cast<TestKind>(i % kNumTestKinds);
      e.grasp_id = std::to_string(i);
      for (int a = 0; a < 3; ++a)
        e.tau_G[a] = (coin(rng) < 0.5 ? -1 : 1) * u(rng) * kTrueTauMax[a];
      e.stable = PredictStable(e.tau_G, kTrueTauMax);
      if (coin(rng) < noise) e.stable = !e.stable;
      out.push_back(e);
    }
  return out;
}

// An example with the given torque and label.
LabelledExample Example(const std::string& object, TestKind test, Eigen::Vector3d tau_G,
                        bool stable) {
  LabelledExample e;
  e.object = object;
  e.test = test;
  e.tau_G = tau_G;
  e.stable = stable;
  return e;
}

void ExpectWithinRelative(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double rel) {
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(got[a], want[a], rel * want[a]) << "axis " << a;
}

TEST(ConfusionMatrix, BalancedAccuracyAndPrecisionByHand) {
  ConfusionMatrix c;
  c.tp = 8;
  c.fn = 2;
  c.tn = 5;
  c.fp = 5;
  EXPECT_DOUBLE_EQ(BalancedAccuracy(c), 0.5 * (0.8 + 0.5));
  EXPECT_DOUBLE_EQ(PrecisionStable(c), 8.0 / 13.0);
  EXPECT_DOUBLE_EQ(RecallStable(c), 0.8);
  ConfusionMatrix one_class;
  one_class.tp = 3;
  one_class.fn = 1;
  EXPECT_TRUE(std::isnan(BalancedAccuracy(one_class)));
  EXPECT_TRUE(std::isnan(PrecisionStable(ConfusionMatrix{})));
  const nlohmann::json j = ConfusionToJson(one_class);
  EXPECT_TRUE(j["balanced_accuracy"].is_null());
  EXPECT_EQ(j["n"], 4);
}

TEST(Agreement, CountsPerTestAndPerObjectWithStableAsPositive) {
  const Eigen::Vector3d tau_max(1, 1, 1);
  const std::vector<LabelledExample> ex = {
      Example("a", TestKind::kLift, {0.5, 0, 0}, true),    // TP
      Example("a", TestKind::kLift, {0.5, 0, 0}, false),   // FP
      Example("a", TestKind::kSlide, {0, 2, 0}, false),    // TN
      Example("b", TestKind::kSlide, {0, 0, -2}, true),    // FN
      Example("b", TestKind::kHold, {0, 0, -1}, true),     // TP (|τ| = τmax is stable)
  };
  const AgreementReport r = Agreement(ex, tau_max);
  EXPECT_EQ(r.all.tp, 2);
  EXPECT_EQ(r.all.fp, 1);
  EXPECT_EQ(r.all.tn, 1);
  EXPECT_EQ(r.all.fn, 1);
  const ConfusionMatrix& lift = r.by_test[static_cast<size_t>(TestKind::kLift)];
  EXPECT_EQ(lift.tp, 1);
  EXPECT_EQ(lift.fp, 1);
  EXPECT_EQ(r.by_test[static_cast<size_t>(TestKind::kHold)].tp, 1);
  const ConfusionMatrix& slide = r.by_test[static_cast<size_t>(TestKind::kSlide)];
  EXPECT_EQ(slide.tn, 1);
  EXPECT_EQ(slide.fn, 1);
  EXPECT_EQ(r.by_object.at("a").Total(), 3);
  EXPECT_EQ(r.by_object.at("b").fn, 1);
  // Recommended at m = 0.4: only torques ≤ 0.4 τmax.
  const AgreementReport rec = AgreementRecommended(ex, Limits{tau_max, 0.4});
  EXPECT_EQ(rec.all.tp + rec.all.fp, 0);
}

TEST(Agreement, CountsSlippedFalsePositivesSeparately) {
  LabelledExample e = Example("a", TestKind::kSlide, {0.1, 0, 0}, false);
  e.slipped = true;
  const AgreementReport r = Agreement({e}, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(r.all.fp, 1);
  EXPECT_EQ(r.all.fp_slipped, 1);
}

TEST(AssignFolds, SortedObjectNamesRoundRobinCappedAtObjectCount) {
  const std::vector<LabelledExample> ex = {
      Example("c", TestKind::kLift, {0, 0, 0}, true), Example("a", TestKind::kLift, {0, 0, 0}, true),
      Example("d", TestKind::kLift, {0, 0, 0}, true), Example("b", TestKind::kLift, {0, 0, 0}, true),
      Example("a", TestKind::kLift, {0, 0, 0}, true)};
  const auto two = AssignFolds(ex, 2);
  EXPECT_EQ(two.at("a"), 0);
  EXPECT_EQ(two.at("b"), 1);
  EXPECT_EQ(two.at("c"), 0);
  EXPECT_EQ(two.at("d"), 1);
  const auto many = AssignFolds(ex, 10);
  EXPECT_EQ(many.at("d"), 3);
}

TEST(FitLimits, RecoversKnownLimitsFromCleanLabels) {
  std::mt19937_64 rng(20240611);
  const auto ex = Synthetic(rng, 12, 150, 0.0);
  for (const Eigen::Vector3d& prior : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0.2, 0.2, 0.2),
                                      Eigen::Vector3d(0.05, 0.5, 5.0)}) {
    const FitResult fit = FitLimits(ex, Limits{prior, 1.0}, CalibrationParams{});
    ExpectWithinRelative(fit.limits.tau_max_Nm, kTrueTauMax, 0.03);
    EXPECT_DOUBLE_EQ(fit.balanced_accuracy, 1.0);
    EXPECT_TRUE(fit.warnings.empty());
    for (int a = 0; a < 3; ++a) {
      const AxisFit& f = fit.axes[static_cast<size_t>(a)];
      ASSERT_TRUE(f.upper_Nm.has_value());
      EXPECT_LE(f.lower_Nm, kTrueTauMax[a]);
      EXPECT_GT(*f.upper_Nm, kTrueTauMax[a]);
      EXPECT_FALSE(f.kept_prior);
    }
    // Clean labels: every recommended example is stable up to margin ≈ 1.
    EXPECT_NEAR(fit.limits.margin_threshold, 1.0, 0.03);
  }
}

TEST(Calibrate, HeldOutBalancedAccuracyIsNearOneOnCleanLabels) {
  std::mt19937_64 rng(7);
  const auto ex = Synthetic(rng, 12, 150, 0.0);
  const Limits prior{Eigen::Vector3d(1, 1, 1), 1.0};
  const Calibration c = Calibrate(ex, prior, CalibrationParams{});
  EXPECT_EQ(c.n_objects, 12);
  EXPECT_EQ(c.n_examples[0] + c.n_examples[1] + c.n_examples[2], 1800);
  const CrossValidation& cv = c.cross_validation;
  ASSERT_EQ(cv.folds, 5);
  ASSERT_EQ(cv.per_fold.size(), 5u);
  EXPECT_EQ(cv.after.all.Total(), 1800);  // every example held out exactly once
  for (const auto& f : cv.per_fold) ExpectWithinRelative(f.fit.limits.tau_max_Nm, kTrueTauMax, 0.05);
  EXPECT_GT(BalancedAccuracy(cv.after.all), 0.98);
  for (int t = 0; t < kNumTestKinds; ++t)
    EXPECT_GT(BalancedAccuracy(cv.after.by_test[static_cast<size_t>(t)]), 0.97);
  EXPECT_LT(BalancedAccuracy(cv.before.all), BalancedAccuracy(cv.after.all));
  EXPECT_GT(PrecisionStable(cv.after_recommended.all), 0.97);
  ExpectWithinRelative(c.fit.limits.tau_max_Nm, kTrueTauMax, 0.03);
}

TEST(Calibrate, StaysCloseWithFivePercentLabelNoise) {
  std::mt19937_64 rng(99);
  const auto ex = Synthetic(rng, 12, 200, 0.05);
  const Calibration c = Calibrate(ex, Limits{Eigen::Vector3d(1, 1, 1), 1.0}, CalibrationParams{});
  ExpectWithinRelative(c.fit.limits.tau_max_Nm, kTrueTauMax, 0.08);
  // Against noisy labels the best achievable held-out figure is about 0.95.
  EXPECT_GT(BalancedAccuracy(c.cross_validation.after.all), 0.88);
  EXPECT_GT(PrecisionStable(c.cross_validation.after_recommended.all), 0.85);
}

TEST(FitLimits, IsIndependentOfExampleOrderAndRepeatable) {
  std::mt19937_64 rng(3);
  auto ex = Synthetic(rng, 6, 100, 0.05);
  const Limits prior{Eigen::Vector3d(1, 1, 1), 1.0};
  const FitResult a = FitLimits(ex, prior, CalibrationParams{});
  const FitResult b = FitLimits(ex, prior, CalibrationParams{});
  std::shuffle(ex.begin(), ex.end(), rng);
  const FitResult c = FitLimits(ex, prior, CalibrationParams{});
  EXPECT_EQ(a.limits.tau_max_Nm, b.limits.tau_max_Nm);
  EXPECT_EQ(a.limits.tau_max_Nm, c.limits.tau_max_Nm);
  EXPECT_EQ(a.limits.margin_threshold, c.limits.margin_threshold);
}

TEST(FitLimits, KeepsThePriorOnAnAxisTheDataDoNotBound) {
  // |τ_y| is always far below any limit: the data only say τmax_y ≥ 0.01.
  std::vector<LabelledExample> ex;
  for (int i = 1; i <= 40; ++i) {
    const double x = i / 50.0;  // 0.02 .. 0.8, true τmax_x = 0.4
    ex.push_back(Example("o" + std::to_string(i % 4), TestKind::kLift,
                         {x, 0.01 * (i % 2), 0.0}, x <= 0.4));
  }
  const FitResult fit = FitLimits(ex, Limits{Eigen::Vector3d(1, 0.5, 2), 1.0}, CalibrationParams{});
  EXPECT_NEAR(fit.limits.tau_max_Nm.x(), std::sqrt(0.40 * 0.42), 1e-12);  // gap 0.40 | 0.42
  EXPECT_EQ(fit.limits.tau_max_Nm.y(), 0.5);
  EXPECT_EQ(fit.limits.tau_max_Nm.z(), 2.0);
  EXPECT_TRUE(fit.axes[1].kept_prior);
  EXPECT_FALSE(fit.axes[1].upper_Nm.has_value());
  EXPECT_DOUBLE_EQ(fit.axes[1].lower_Nm, 0.01);
  // A prior below what the data admit is raised to the largest admitted value.
  const FitResult low = FitLimits(ex, Limits{Eigen::Vector3d(1, 0.001, 2), 1.0}, CalibrationParams{});
  EXPECT_DOUBLE_EQ(low.limits.tau_max_Nm.y(), 0.01);
  EXPECT_FALSE(low.axes[1].kept_prior);
}

TEST(FitLimits, MovesTheAxisThatExplainsTheFailuresNotTheFirstAxis) {
  // Failures come from y (|τ_y| > 0.05) and happen only where |τ_x| ≥ 0.02: a cut on x alone
  // reaches BA 0.7, and fitting x first would leave no unstable example for y to explain.
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 50; ++i) {
    ex.push_back(Example("a", TestKind::kSlide, {0.001 * i, 0.001 * (i % 50), 0}, true));
    ex.push_back(Example("b", TestKind::kSlide, {0.02 + 0.0006 * i, 0.06 + 0.001 * i, 0}, false));
  }
  const FitResult fit = FitLimits(ex, Limits{Eigen::Vector3d(0.5, 0.1, 1), 1.0}, CalibrationParams{});
  EXPECT_DOUBLE_EQ(fit.balanced_accuracy, 1.0);
  EXPECT_NEAR(fit.limits.tau_max_Nm.y(), std::sqrt(0.049 * 0.06), 1e-12);
  EXPECT_EQ(fit.limits.tau_max_Nm.x(), 0.5);  // the data do not bound x
  EXPECT_TRUE(fit.axes[0].kept_prior);
}

TEST(FitMarginThreshold, MaximisesPrecisionSubjectToTheRecallFloor) {
  // τmax = 1 on x: margins are |τ_x|. Stable 0.1 0.2 0.3 0.6 0.8, unstable 0.5 0.7 0.9.
  std::vector<LabelledExample> ex;
  for (double m : {0.1, 0.2, 0.3, 0.6, 0.8}) ex.push_back(Example("a", TestKind::kLift, {m, 0, 0}, true));
  for (double m : {0.5, 0.7, 0.9}) ex.push_back(Example("a", TestKind::kLift, {m, 0, 0}, false));
  const Eigen::Vector3d tau_max(1, 1, 1);
  // Recall ≥ 0.5 needs 3 of 5 stable: precision 1 at {0.1, 0.2, 0.3}.
  EXPECT_NEAR(FitMarginThreshold(ex, tau_max, 1.0, 0.5), std::sqrt(0.3 * 0.5), 1e-12);
  // Recall ≥ 0.8 needs 4: precision 4/5 up to 0.6 beats 5/7 up to 0.8.
  EXPECT_NEAR(FitMarginThreshold(ex, tau_max, 1.0, 0.8), std::sqrt(0.6 * 0.7), 1e-12);
  // Recall 1 needs every stable example: 5/7 at 0.8 beats 5/8 at 0.9.
  EXPECT_NEAR(FitMarginThreshold(ex, tau_max, 1.0, 1.0), std::sqrt(0.8 * 0.9), 1e-12);
}

TEST(Calibrate, AllStableLabelsKeepThePriorWithAWarningAndNullAccuracy) {
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 20; ++i)
    ex.push_back(Example("o" + std::to_string(i % 3), TestKind::kLift, {0.01 * i, 0, 0}, true));
  const Limits prior{Eigen::Vector3d(0.3, 0.05, 0.9), 0.8};
  const Calibration c = Calibrate(ex, prior, CalibrationParams{});
  EXPECT_EQ(c.fit.limits.tau_max_Nm, prior.tau_max_Nm);
  EXPECT_EQ(c.fit.limits.margin_threshold, prior.margin_threshold);
  EXPECT_TRUE(std::isnan(c.fit.balanced_accuracy));
  ASSERT_FALSE(c.fit.warnings.empty());
  EXPECT_NE(c.fit.warnings[0].find("all stable"), std::string::npos);
  const nlohmann::json j = CalibrationToJson(c);
  EXPECT_TRUE(j["training"]["balanced_accuracy"].is_null());
  EXPECT_TRUE(j["held_out"]["balanced_accuracy_after"]["all"].is_null());
  EXPECT_FALSE(j["warnings"].empty());
}

TEST(Calibrate, AllUnstableLabelsKeepThePriorWithAWarning) {
  std::vector<LabelledExample> ex;
  for (int i = 0; i < 20; ++i)
    ex.push_back(Example("o" + std::to_string(i % 3), TestKind::kSlide, {0, 0.01 * i, 0}, false));
  const Limits prior{Eigen::Vector3d(0.3, 0.05, 0.9), 1.0};
  const Calibration c = Calibrate(ex, prior, CalibrationParams{});
  EXPECT_EQ(c.fit.limits.tau_max_Nm, prior.tau_max_Nm);
  ASSERT_FALSE(c.fit.warnings.empty());
  EXPECT_NE(c.fit.warnings[0].find("all unstable"), std::string::npos);
  EXPECT_TRUE(std::isnan(BalancedAccuracy(c.cross_validation.after.all)));
  EXPECT_TRUE(std::isnan(PrecisionStable(c.fitted_agreement.all)) ||
              PrecisionStable(c.fitted_agreement.all) == 0.0);
}

TEST(Calibrate, RejectsNoExamplesAndBadPriors) {
  EXPECT_THROW(Calibrate({}, Limits{}, CalibrationParams{}), InputError);
  const std::vector<LabelledExample> ex = {Example("a", TestKind::kLift, {0, 0, 0}, true)};
  EXPECT_THROW(Calibrate(ex, Limits{Eigen::Vector3d(1, 0, 1), 1.0}, CalibrationParams{}),
               InputError);
  CalibrationParams bad;
  bad.recall_floor = 1.5;
  EXPECT_THROW(Calibrate(ex, Limits{}, bad), InputError);
}

TEST(Calibrate, OneObjectGivesNoHeldOutFiguresButStillFits) {
  std::mt19937_64 rng(5);
  const auto ex = Synthetic(rng, 1, 600, 0.0);
  const Calibration c = Calibrate(ex, Limits{}, CalibrationParams{});
  EXPECT_EQ(c.cross_validation.folds, 0);
  EXPECT_FALSE(c.cross_validation.warnings.empty());
  EXPECT_TRUE(CalibrationToJson(c)["held_out"].is_null());
  ExpectWithinRelative(c.fit.limits.tau_max_Nm, kTrueTauMax, 0.05);
}

TEST(LimitsToJson, IsReadBackByApplyLimits) {
  std::mt19937_64 rng(11);
  const auto ex = Synthetic(rng, 4, 100, 0.0);
  const Calibration c = Calibrate(ex, Limits{}, CalibrationParams{});
  const auto dir = testing::TempDir("calibration_limits");
  const std::string path = (dir / "limits.json").string();
  WriteJsonFile(path, LimitsToJson(c, "synthetic"));
  GripperSpec spec;
  ApplyLimits(path, spec);
  EXPECT_EQ(spec.tau_max_Nm, c.fit.limits.tau_max_Nm);
  EXPECT_EQ(spec.ranking.margin_threshold, c.fit.limits.margin_threshold);
  const nlohmann::json j = ReadJsonFile(path);
  EXPECT_EQ(j["fitted"]["n_examples"]["total"], 400);
  EXPECT_EQ(j["fitted"]["folds"], 4);
  EXPECT_EQ(j["source"], "synthetic");
}

}  // namespace
}  // namespace graspscore

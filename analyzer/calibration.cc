#include "analyzer/calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/pose.h"

namespace graspscore {

const char* TestKindName(TestKind test) {
  switch (test) {
    case TestKind::kLift: return "lift";
    case TestKind::kHold: return "hold";
    case TestKind::kSlide: return "slide";
  }
  return "?";
}

std::optional<TestKind> ParseTestKind(std::string_view name) {
  if (name == "lift") return TestKind::kLift;
  if (name == "hold") return TestKind::kHold;
  if (name == "slide") return TestKind::kSlide;
  return std::nullopt;
}

bool PredictStable(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm) {
  return (tau_G.cwiseAbs().array() <= tau_max_Nm.array()).all();
}

bool PredictRecommended(const Eigen::Vector3d& tau_G, const Limits& limits) {
  return PredictStable(tau_G, limits.margin_threshold * limits.tau_max_Nm);
}

void ConfusionMatrix::Add(bool predicted_stable, const LabelledExample& e) {
  if (predicted_stable) {
    if (e.stable) {
      ++tp;
    } else {
      ++fp;
      fp_slipped += e.slipped;
    }
  } else {
    e.stable ? ++fn : ++tn;
  }
}

ConfusionMatrix& ConfusionMatrix::operator+=(const ConfusionMatrix& o) {
  tp += o.tp;
  fp += o.fp;
  tn += o.tn;
  fn += o.fn;
  fp_slipped += o.fp_slipped;
  return *this;
}

double BalancedAccuracy(const ConfusionMatrix& c) {
  if (c.tp + c.fn == 0 || c.tn + c.fp == 0) return std::numeric_limits<double>::quiet_NaN();
  return 0.5 * (static_cast<double>(c.tp) / (c.tp + c.fn) +
                static_cast<double>(c.tn) / (c.tn + c.fp));
}

double PrecisionStable(const ConfusionMatrix& c) {
  if (c.tp + c.fp == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(c.tp) / (c.tp + c.fp);
}

double RecallStable(const ConfusionMatrix& c) {
  if (c.tp + c.fn == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(c.tp) / (c.tp + c.fn);
}

void AgreementReport::Add(bool predicted_stable, const LabelledExample& e) {
  all.Add(predicted_stable, e);
  by_test[static_cast<size_t>(e.test)].Add(predicted_stable, e);
  by_object[e.object].Add(predicted_stable, e);
}

AgreementReport Agreement(const std::vector<LabelledExample>& examples,
                          const Eigen::Vector3d& tau_max_Nm) {
  AgreementReport r;
  for (const auto& e : examples) r.Add(PredictStable(e.tau_G, tau_max_Nm), e);
  return r;
}

AgreementReport AgreementRecommended(const std::vector<LabelledExample>& examples,
                                     const Limits& limits) {
  AgreementReport r;
  for (const auto& e : examples) r.Add(PredictRecommended(e.tau_G, limits), e);
  return r;
}

namespace {

// A threshold strictly inside the gap (lower, upper]: the geometric midpoint, or half of
// upper when lower is 0.
double GapMidpoint(double lower, double upper) {
  return lower > 0 ? std::sqrt(lower * upper) : 0.5 * upper;
}

// The training set in the form the fit works on.
struct FitData {
  std::vector<Eigen::Vector3d> abs_tau;  // |τ_G| per example
  std::vector<char> stable;
  long long P = 0;  // stable examples
  long long N = 0;  // unstable examples
};

FitData MakeFitData(const std::vector<LabelledExample>& examples) {
  FitData d;
  d.abs_tau.reserve(examples.size());
  d.stable.reserve(examples.size());
  for (const auto& e : examples) {
    d.abs_tau.push_back(e.tau_G.cwiseAbs());
    d.stable.push_back(e.stable ? 1 : 0);
    (e.stable ? d.P : d.N) += 1;
  }
  return d;
}

// Example i passes every axis except `skip` (−1: every axis).
bool Passes(const FitData& d, size_t i, const Eigen::Vector3d& t, int skip) {
  for (int a = 0; a < 3; ++a)
    if (a != skip && d.abs_tau[i][a] > t[a]) return false;
  return true;
}

// BA·2PN − PN = TP·N − FP·P: the balanced accuracy as an exact integer score.
long long Score(const FitData& d, const Eigen::Vector3d& t) {
  long long tp = 0, fp = 0;
  for (size_t i = 0; i < d.stable.size(); ++i)
    if (Passes(d, i, t, -1)) (d.stable[i] ? tp : fp) += 1;
  return tp * d.N - fp * d.P;
}

// The best cut on one axis with the other two held.
struct AxisCut {
  double threshold = 0.0;
  long long score = 0;  // Score() with this threshold
};

// The best threshold on `axis` with the other two held at t (see the header comment).
AxisCut BestAxisCut(const FitData& d, const Eigen::Vector3d& t, int axis, double prior) {
  std::vector<std::pair<double, char>> v;
  for (size_t i = 0; i < d.stable.size(); ++i)
    if (Passes(d, i, t, axis)) v.emplace_back(d.abs_tau[i][axis], d.stable[i]);
  if (v.empty()) return {t[axis], 0};  // the axis decides nothing here
  std::sort(v.begin(), v.end());
  // Distinct values and the counts admitted by the cut after each group.
  std::vector<double> values;
  std::vector<long long> score{0};  // score[c]: cut admitting the first c groups
  long long tp = 0, fp = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    (v[i].second ? tp : fp) += 1;
    if (i + 1 == v.size() || v[i + 1].first != v[i].first) {
      values.push_back(v[i].first);
      score.push_back(tp * d.N - fp * d.P);
    }
  }
  const size_t G = values.size();
  // Cut 0 admits nothing, which a positive threshold cannot do when the smallest value is 0.
  const size_t first = values[0] > 0 ? 0 : 1;
  const long long best = *std::max_element(score.begin() + static_cast<long>(first), score.end());
  std::vector<size_t> tied;
  for (size_t c = first; c <= G; ++c)
    if (score[c] == best) tied.push_back(c);
  const size_t c = tied[(tied.size() - 1) / 2];
  if (c == G) return {prior >= values[G - 1] ? prior : values[G - 1], best};
  if (c == 0) return {prior < values[0] ? prior : 0.5 * values[0], best};
  return {GapMidpoint(values[c - 1], values[c]), best};
}

struct DescentResult {
  Eigen::Vector3d t;
  long long score = 0;
  int steps = 0;
  bool converged = false;
};

// Greedy coordinate ascent: each step moves the one axis whose best cut raises the score
// most; at a local optimum every axis is centred among its tied cuts, and the ascent goes
// on if that opened a better cut.
DescentResult CoordinateDescent(const FitData& d, const Eigen::Vector3d& start,
                                const Eigen::Vector3d& prior, int max_steps) {
  DescentResult r;
  r.t = start;
  long long score = Score(d, r.t);
  for (int step = 1; step <= max_steps; ++step) {
    r.steps = step;
    std::array<AxisCut, 3> cuts;
    int best = -1;
    for (int a = 0; a < 3; ++a) {
      cuts[static_cast<size_t>(a)] = BestAxisCut(d, r.t, a, prior[a]);
      const long long s = cuts[static_cast<size_t>(a)].score;
      if (s > score && (best < 0 || s > cuts[static_cast<size_t>(best)].score)) best = a;
    }
    if (best >= 0) {
      r.t[best] = cuts[static_cast<size_t>(best)].threshold;
      score = cuts[static_cast<size_t>(best)].score;
      continue;
    }
    bool moved = false;
    for (int a = 0; a < 3; ++a) {
      const double centred = BestAxisCut(d, r.t, a, prior[a]).threshold;
      moved |= centred != r.t[a];
      r.t[a] = centred;
    }
    if (!moved) {
      r.converged = true;
      break;
    }
    score = Score(d, r.t);
  }
  r.score = score;
  return r;
}

// The data's bracket around each axis' threshold among the examples passing the others.
std::array<AxisFit, 3> DescribeAxes(const FitData& d, const Eigen::Vector3d& t,
                                    const Eigen::Vector3d& prior) {
  std::array<AxisFit, 3> axes;
  for (int a = 0; a < 3; ++a) {
    AxisFit& f = axes[static_cast<size_t>(a)];
    for (size_t i = 0; i < d.stable.size(); ++i) {
      if (!Passes(d, i, t, a)) continue;
      const double x = d.abs_tau[i][a];
      if (x <= t[a])
        f.lower_Nm = std::max(f.lower_Nm, x);
      else if (!f.upper_Nm || x < *f.upper_Nm)
        f.upper_Nm = x;
    }
    f.kept_prior = t[a] == prior[a];
  }
  return axes;
}

}  // namespace

double FitMarginThreshold(const std::vector<LabelledExample>& examples,
                          const Eigen::Vector3d& tau_max_Nm, double prior_threshold,
                          double recall_floor) {
  std::vector<std::pair<double, char>> v;
  long long P = 0;
  for (const auto& e : examples) {
    v.emplace_back(e.tau_G.cwiseAbs().cwiseQuotient(tau_max_Nm).maxCoeff(), e.stable ? 1 : 0);
    P += e.stable;
  }
  if (P == 0) return prior_threshold;
  std::sort(v.begin(), v.end());
  const long long need = static_cast<long long>(std::ceil(recall_floor * static_cast<double>(P) - 1e-9));
  std::vector<double> values;
  long long tp = 0, fp = 0, best_tp = 0, best_fp = 0;
  size_t best_c = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    (v[i].second ? tp : fp) += 1;
    if (i + 1 < v.size() && v[i + 1].first == v[i].first) continue;
    values.push_back(v[i].first);
    if (tp < need || values.back() <= 0) continue;
    // Precision tp/(tp+fp) ≥ best: ties go to the larger cut.
    if (best_c == 0 || tp * (best_tp + best_fp) >= best_tp * (tp + fp)) {
      best_c = values.size();
      best_tp = tp;
      best_fp = fp;
    }
  }
  const size_t G = values.size();
  if (best_c == 0) return prior_threshold;  // every margin is 0
  if (best_c == G) return prior_threshold >= values[G - 1] ? prior_threshold : values[G - 1];
  return GapMidpoint(values[best_c - 1], values[best_c]);
}

FitResult FitLimits(const std::vector<LabelledExample>& examples, const Limits& prior,
                    const CalibrationParams& params) {
  const FitData d = MakeFitData(examples);
  FitResult r;
  r.limits = prior;
  if (d.P == 0 || d.N == 0) {
    r.balanced_accuracy = std::numeric_limits<double>::quiet_NaN();
    r.warnings.push_back(
        std::string("the ") + std::to_string(examples.size()) + " training examples are all " +
        (d.P == 0 ? "unstable" : "stable") +
        ": balanced accuracy is undefined and the prior limits are kept");
    r.axes = DescribeAxes(d, prior.tau_max_Nm, prior.tau_max_Nm);
    return r;
  }
  Eigen::Vector3d open = Eigen::Vector3d::Zero();
  for (const auto& a : d.abs_tau) open = open.cwiseMax(a);
  for (int a = 0; a < 3; ++a)
    if (!(open[a] > 0)) open[a] = prior.tau_max_Nm[a];
  const int steps = std::max(1, params.max_steps);
  const DescentResult from_prior = CoordinateDescent(d, prior.tau_max_Nm, prior.tau_max_Nm, steps);
  const DescentResult from_open = CoordinateDescent(d, open, prior.tau_max_Nm, steps);
  const DescentResult& best = from_open.score > from_prior.score ? from_open : from_prior;
  if (!best.converged)
    r.warnings.push_back("coordinate ascent did not settle within " + std::to_string(steps) +
                         " steps");
  r.limits.tau_max_Nm = best.t;
  r.steps = best.steps;
  r.axes = DescribeAxes(d, best.t, prior.tau_max_Nm);
  r.balanced_accuracy = BalancedAccuracy(Agreement(examples, best.t).all);
  r.limits.margin_threshold =
      FitMarginThreshold(examples, best.t, prior.margin_threshold, params.recall_floor);
  return r;
}

std::map<std::string, int> AssignFolds(const std::vector<LabelledExample>& examples, int folds) {
  std::set<std::string> names;
  for (const auto& e : examples) names.insert(e.object);
  const int k = std::max(1, std::min(folds, static_cast<int>(names.size())));
  std::map<std::string, int> fold;
  int i = 0;
  for (const auto& n : names) fold[n] = i++ % k;
  return fold;
}

CrossValidation CrossValidate(const std::vector<LabelledExample>& examples, const Limits& prior,
                              const CalibrationParams& params) {
  CrossValidation cv;
  const std::map<std::string, int> fold = AssignFolds(examples, params.folds);
  const int n_objects = static_cast<int>(fold.size());
  if (params.folds < 2 || n_objects < 2) {
    cv.warnings.push_back("k-fold validation by object needs at least 2 objects and 2 folds (got " +
                          std::to_string(n_objects) + " objects, " +
                          std::to_string(params.folds) + " folds): no held-out figures");
    return cv;
  }
  cv.folds = std::min(params.folds, n_objects);
  if (cv.folds < params.folds)
    cv.warnings.push_back("folds capped at the number of objects: " + std::to_string(cv.folds));
  for (int f = 0; f < cv.folds; ++f) {
    FoldResult fr;
    for (const auto& [name, k] : fold)
      if (k == f) fr.held_out_objects.push_back(name);
    std::vector<LabelledExample> train, test;
    for (const auto& e : examples) (fold.at(e.object) == f ? test : train).push_back(e);
    fr.fit = FitLimits(train, prior, params);
    for (const auto& w : fr.fit.warnings) cv.warnings.push_back("fold " + std::to_string(f) + ": " + w);
    for (const auto& e : test) {
      cv.before.Add(PredictStable(e.tau_G, prior.tau_max_Nm), e);
      cv.after.Add(PredictStable(e.tau_G, fr.fit.limits.tau_max_Nm), e);
      cv.before_recommended.Add(PredictRecommended(e.tau_G, prior), e);
      cv.after_recommended.Add(PredictRecommended(e.tau_G, fr.fit.limits), e);
    }
    cv.per_fold.push_back(std::move(fr));
  }
  return cv;
}

Calibration Calibrate(const std::vector<LabelledExample>& examples, const Limits& prior,
                      const CalibrationParams& params) {
  if (examples.empty()) ThrowInput("calibration", "", "no labelled examples");
  for (int a = 0; a < 3; ++a)
    if (!(prior.tau_max_Nm[a] > 0) || !std::isfinite(prior.tau_max_Nm[a]))
      ThrowInput("calibration", "prior tau_max_Nm[" + std::to_string(a) + "]",
                 "must be finite and > 0, got " + FormatNumber(prior.tau_max_Nm[a]));
  if (!(prior.margin_threshold > 0))
    ThrowInput("calibration", "prior margin_threshold",
               "must be > 0, got " + FormatNumber(prior.margin_threshold));
  if (!(params.recall_floor >= 0 && params.recall_floor <= 1))
    ThrowInput("calibration", "recall_floor",
               "must be in [0, 1], got " + FormatNumber(params.recall_floor));
  Calibration c;
  c.prior = prior;
  c.params = params;
  for (const auto& e : examples) ++c.n_examples[static_cast<size_t>(e.test)];
  c.n_objects = static_cast<int>(AssignFolds(examples, 1).size());
  c.fit = FitLimits(examples, prior, params);
  c.cross_validation = CrossValidate(examples, prior, params);
  c.prior_agreement = Agreement(examples, prior.tau_max_Nm);
  c.fitted_agreement = Agreement(examples, c.fit.limits.tau_max_Nm);
  c.prior_recommended = AgreementRecommended(examples, prior);
  c.fitted_recommended = AgreementRecommended(examples, c.fit.limits);
  return c;
}

namespace {

nlohmann::json Ratio(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// {all, lift, hold, slide} of one figure of a report.
template <typename Figure>
nlohmann::json PerTest(const AgreementReport& r, Figure figure) {
  nlohmann::json j = {{"all", Ratio(figure(r.all))}};
  for (int t = 0; t < kNumTestKinds; ++t)
    j[TestKindName(static_cast<TestKind>(t))] = Ratio(figure(r.by_test[static_cast<size_t>(t)]));
  return j;
}

nlohmann::json LimitsJson(const Limits& l) {
  return {{"tau_max_Nm", Vec3ToJson(l.tau_max_Nm)}, {"margin_threshold", l.margin_threshold}};
}

}  // namespace

nlohmann::json ConfusionToJson(const ConfusionMatrix& c) {
  return {{"tp", c.tp},
          {"fp", c.fp},
          {"tn", c.tn},
          {"fn", c.fn},
          {"fp_slipped", c.fp_slipped},
          {"n", c.Total()},
          {"balanced_accuracy", Ratio(BalancedAccuracy(c))},
          {"precision_stable", Ratio(PrecisionStable(c))},
          {"recall_stable", Ratio(RecallStable(c))}};
}

nlohmann::json AgreementToJson(const AgreementReport& r) {
  nlohmann::json j = {{"all", ConfusionToJson(r.all)}};
  for (int t = 0; t < kNumTestKinds; ++t)
    j[TestKindName(static_cast<TestKind>(t))] = ConfusionToJson(r.by_test[static_cast<size_t>(t)]);
  nlohmann::json objects = nlohmann::json::object();
  for (const auto& [name, cm] : r.by_object) objects[name] = ConfusionToJson(cm);
  j["by_object"] = std::move(objects);
  return j;
}

nlohmann::json CalibrationToJson(const Calibration& c) {
  nlohmann::json n_examples = nlohmann::json::object();
  int total = 0;
  for (int t = 0; t < kNumTestKinds; ++t) {
    n_examples[TestKindName(static_cast<TestKind>(t))] = c.n_examples[static_cast<size_t>(t)];
    total += c.n_examples[static_cast<size_t>(t)];
  }
  n_examples["total"] = total;
  nlohmann::json axes = nlohmann::json::array();
  const char* names[3] = {"x", "y", "z"};
  for (size_t a = 0; a < 3; ++a) {
    const AxisFit& f = c.fit.axes[a];
    axes.push_back({{"axis", names[a]},
                    {"lower_Nm", f.lower_Nm},
                    {"upper_Nm", f.upper_Nm ? nlohmann::json(*f.upper_Nm) : nlohmann::json()},
                    {"kept_prior", f.kept_prior}});
  }
  const CrossValidation& cv = c.cross_validation;
  nlohmann::json held_out;  // null without folds
  nlohmann::json fold_objects = nlohmann::json::array();
  nlohmann::json per_fold = nlohmann::json::array();
  if (cv.folds > 0) {
    for (const auto& f : cv.per_fold) {
      fold_objects.push_back(f.held_out_objects);
      nlohmann::json pf = LimitsJson(f.fit.limits);
      pf["held_out_objects"] = f.held_out_objects;
      pf["training_balanced_accuracy"] = Ratio(f.fit.balanced_accuracy);
      per_fold.push_back(std::move(pf));
    }
    held_out = {
        {"balanced_accuracy_before", PerTest(cv.before, BalancedAccuracy)},
        {"balanced_accuracy_after", PerTest(cv.after, BalancedAccuracy)},
        {"precision_stable_before", PerTest(cv.before, PrecisionStable)},
        {"precision_stable_after", PerTest(cv.after, PrecisionStable)},
        {"precision_recommended_before", PerTest(cv.before_recommended, PrecisionStable)},
        {"precision_recommended_after", PerTest(cv.after_recommended, PrecisionStable)},
        {"confusion_before", AgreementToJson(cv.before)},
        {"confusion_after", AgreementToJson(cv.after)},
        {"recommended_before", AgreementToJson(cv.before_recommended)},
        {"recommended_after", AgreementToJson(cv.after_recommended)}};
  }
  nlohmann::json warnings = c.fit.warnings;
  for (const auto& w : cv.warnings) warnings.push_back(w);
  return {
      {"objective",
       "tau_max: maximise balanced accuracy 1/2 (TP/(TP+FN) + TN/(TN+FP)) over the pooled "
       "training examples, stable = positive, predicted stable iff |tau_G,i| <= tau_max_i for "
       "every axis; greedy coordinate ascent (each step moves the axis whose best cut gains "
       "most) over thresholds at geometric midpoints of neighbouring sorted |tau_G,i|, ties "
       "to the median cut, from the prior and from all-open limits (the better kept)"},
      {"margin_objective",
       "margin_threshold: maximise the precision of recommended (max_i |tau_G,i|/tau_max_i <= "
       "m, fitted tau_max) subject to recall of stable examples >= recall_floor; ties to the "
       "largest m"},
      {"recall_floor", c.params.recall_floor},
      {"n_examples", std::move(n_examples)},
      {"n_objects", c.n_objects},
      {"prior", LimitsJson(c.prior)},
      {"training",
       {{"balanced_accuracy", Ratio(c.fit.balanced_accuracy)},
        {"steps", c.fit.steps},
        {"axes", std::move(axes)}}},
      {"folds", cv.folds},
      {"fold_objects", std::move(fold_objects)},
      {"per_fold", std::move(per_fold)},
      {"held_out", std::move(held_out)},
      {"in_sample",
       {{"prior", AgreementToJson(c.prior_agreement)},
        {"fitted", AgreementToJson(c.fitted_agreement)},
        {"prior_recommended", AgreementToJson(c.prior_recommended)},
        {"fitted_recommended", AgreementToJson(c.fitted_recommended)}}},
      {"warnings", std::move(warnings)}};
}

nlohmann::json LimitsToJson(const Calibration& c, const std::string& source) {
  return {{"schema", "graspscore.limits/1"},
          {"tau_max_Nm", Vec3ToJson(c.fit.limits.tau_max_Nm)},
          {"margin_threshold", c.fit.limits.margin_threshold},
          {"source", source},
          {"fitted", CalibrationToJson(c)}};
}

}  // namespace graspscore

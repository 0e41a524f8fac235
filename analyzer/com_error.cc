#include "analyzer/com_error.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/pose.h"
#include "analyzer/ranges.h"
#include "analyzer/seed.h"

namespace graspscore {
namespace {

void CheckEstimate(const ComEstimateReport& e, const std::string& where) {
  if (!e.com_W.allFinite()) ThrowInput(where, "com", "not finite");
  CheckVec(e.com_W, ranges::kPositionM, where, "com");
  if (!(e.sigma_m >= 0.0) || e.sigma_m > 1.0)
    ThrowInput(where, "com-sigma", FormatSig(e.sigma_m) + " m (expected 0 to 1 m)");
  if (e.samples < 1) ThrowInput(where, "com-samples", std::to_string(e.samples) + " (expected ≥ 1)");
  if (!(e.min_probability >= 0.0 && e.min_probability <= 1.0))
    ThrowInput(where, "com-min-probability", FormatSig(e.min_probability) + " (expected 0 to 1)");
}

}  // namespace

void ApplyComError(Analysis& a) {
  if (!a.com_estimate) return;
  const ComEstimateReport& e = *a.com_estimate;
  std::vector<int> lift(a.grasps.size(), 0), slide(a.grasps.size(), 0);
  std::mt19937_64 rng(MixSeed(e.seed));
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Matrix3d R_OW = a.X_WO.linear().transpose();
  TorqueScene scene = SceneOf(a);
  const Eigen::Vector3d com_O = a.com_O;
  for (int k = 0; k < e.samples; ++k) {
    const Eigen::Vector3d d_W(normal(rng), normal(rng), normal(rng));
    scene.p_OC = com_O + R_OW * (e.sigma_m * d_W);
    for (std::size_t i = 0; i < a.grasps.size(); ++i) {
      const GraspAnalysis& g = a.grasps[i];
      const GraspLoadPoint lp = LoadPointOf(g);
      lift[i] += AnalyzeLift(scene, g.grasp.X_OG, lp).stable;
      slide[i] += AnalyzeSlide(scene, g.grasp.X_OG, lp).stable;
    }
  }
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    a.grasps[i].p_stable_lift = lift[i] / static_cast<double>(e.samples);
    a.grasps[i].p_stable_slide = slide[i] / static_cast<double>(e.samples);
  }
  RankAndRecommend(a.grasps, a.gripper, e.min_probability);
}

Analysis AnalyzeWithEstimatedCom(const ObjectModel& object, const GripperSpec& gripper, const std::vector<Grasp>& grasps,
                                 const AnalysisOptions& options, const ComEstimateReport& estimate) {
  CheckEstimate(estimate, estimate.source);
  ObjectModel estimated = object;
  estimated.props_O.com_m = object.X_WO.inverse() * estimate.com_W;
  Analysis a = AnalyzeGrasps(estimated, gripper, grasps, options);
  a.mass_properties = "estimated (" + estimate.estimator + ")";
  a.com_estimate = estimate;
  ApplyComError(a);
  return a;
}

nlohmann::json ComEstimateToJson(const ComEstimateReport& e, const Analysis& a) {
  nlohmann::json j = {{"source", e.source},
                      {"estimator", e.estimator},
                      {"com_W", Vec3ToJson(e.com_W)},
                      {"com_O", Vec3ToJson(a.com_O)},
                      {"sigma_m", e.sigma_m},
                      {"samples", e.samples},
                      {"seed", e.seed},
                      {"min_probability", e.min_probability},
                      {"X_W_cloud", PoseToJson(e.X_W_cloud)}};
  if (e.true_com_W) {
    j["true_com_W"] = Vec3ToJson(*e.true_com_W);
    j["error_m"] = (e.com_W - *e.true_com_W).norm();
  }
  return j;
}

ComEstimateReport ComEstimateFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) ThrowInput(where, "com_estimate", "expected an object");
  const std::string at = where + ": com_estimate";
  ComEstimateReport e;
  e.source = String(j, "source", at, "");
  e.estimator = String(j, "estimator", at, "given");
  e.com_W = Vec3FromJson(Require(j, "com_W", where, "com_estimate"), where, "com_estimate.com_W");
  e.sigma_m = RequiredNumber(j, "sigma_m", at);
  const double samples = RequiredNumber(j, "samples", at);
  if (samples != std::floor(samples) || samples < 1 || samples > 1e6)
    ThrowInput(at, "samples", "expected a whole number from 1 to 1e6, got " + FormatNumber(samples));
  e.samples = static_cast<int>(samples);
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) ThrowInput(at, "seed", "expected a whole number ≥ 0, got " + Shown(j["seed"]));
    e.seed = j["seed"].get<std::uint64_t>();
  }
  e.min_probability = RequiredNumber(j, "min_probability", at);
  if (j.contains("X_W_cloud")) e.X_W_cloud = PoseFromJson(j["X_W_cloud"], where, "com_estimate.X_W_cloud");
  if (j.contains("true_com_W")) e.true_com_W = Vec3FromJson(j["true_com_W"], where, "com_estimate.true_com_W");
  CheckEstimate(e, at);
  return e;
}

}  // namespace graspscore

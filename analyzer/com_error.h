// Analysis with an estimated centre of mass (issue 15): the estimate replaces the object's CoM,
// and every grasp gets the share of CoMs drawn from the estimate's error under which it stays
// stable, so that only grasps that hold under that error are recommended.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "analyzer/analysis.h"

namespace graspscore {

// Analyses the grasps with the CoM at estimate.com_W (W of object.X_WO; the object's mass and
// its inertia about the CoM kept), then draws estimate.samples CoMs from N(com_W, σ² I) and
// sets each grasp's p_stable_lift / p_stable_slide to the share of draws under which it is
// stable; ranks with RankAndRecommend(min_probability). InputError for a non-finite estimate,
// a negative or absurd σ (beyond 1 m), samples < 1 or a probability outside [0, 1].
Analysis AnalyzeWithEstimatedCom(const ObjectModel& object, const GripperSpec& gripper, const std::vector<Grasp>& grasps,
                                 const AnalysisOptions& options, const ComEstimateReport& estimate);

// Recomputes the probabilities and the ranking of an analysis with a com_estimate (its grasps'
// torques already computed at the estimate); Reanalyze calls it.
void ApplyComError(Analysis& analysis);

// {source, estimator, com_W, com_O, sigma_m, samples, seed, min_probability[, true_com_W, error_m]}.
nlohmann::json ComEstimateToJson(const ComEstimateReport& e, const Analysis& a);
ComEstimateReport ComEstimateFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace graspscore

// The thesis-table experiment's outputs besides the trials: the rows' explanations, the summary,
// the Markdown table and the HTML report with one filmstrip per object and method.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "experiments/thesis_table/scenes.h"
#include "experiments/thesis_table/trial.h"

namespace graspscore {

// For a row where ours is below the baseline or ours did not hold the object every time: what
// the trials show ("" otherwise). When every trial of both methods held the object within
// rotated_rad, it says so and names the grasps; otherwise one clause per trial of ours below
// the baseline's mean.
std::string WhyNotBetter(const nlohmann::json& row, const std::vector<TrialResult>& trials, double rotated_rad);

// {placement_m, placement_deg, pose_noise_m, pose_noise_deg}.
nlohmann::json TolerancesJson(const TrialTolerances& t);

// {objects, ours_at_least_baseline, baseline_drops, ours_drops, baseline_mean, ours_mean}.
nlohmann::json TableSummary(const nlohmann::json& rows);

// The rows as a Markdown table, with the summary and the explanations under it.
std::string TableMarkdown(const nlohmann::json& doc);

// DIR/index.html and DIR/film/*.png: the table, then per object the scene and trial 1 of each
// method replayed and rendered at its key moments.
void WriteThesisReport(const nlohmann::json& doc, const std::vector<ClutterScene>& scenes, const TrialSetup& setup,
                       const std::string& out_dir);

}  // namespace graspscore

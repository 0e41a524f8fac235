// Rollout records (graspscore.rollout/1 JSON lines) and their pairing with the analytic
// torques of an analysis, giving the labelled examples that calibration and the agreement
// report work on.
//
// Pairing: lift and hold rollouts ↔ the lift τ_G (the same gravity torque); a slide rollout
// at direction_deg ↔ SlideTorque_G recomputed at that θ in the analysis' own scene (any
// angle, not only the analysis' K directions). Labels: "stable" → stable; "rotated",
// "dropped" → unstable; "slipped" → unstable and flagged (or excluded on request);
// "infeasible", "sim_error" → excluded and counted.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/calibration.h"

namespace graspscore {

// Outcome of one rollout.
enum class Outcome { kStable = 0, kRotated, kSlipped, kDropped, kInfeasible, kSimError };
inline constexpr int kNumOutcomes = 6;

// "stable" | "rotated" | "slipped" | "dropped" | "infeasible" | "sim_error".
const char* OutcomeName(Outcome outcome);

// The Outcome named by `name`, or nullopt.
std::optional<Outcome> ParseOutcome(std::string_view name);

// One line of a graspscore.rollout/1 file.
struct RolloutRecord {
  std::string grasp_id;
  TestKind test = TestKind::kLift;
  double direction_deg = 0.0;     // slide direction θ from world +x [deg]; 0 for lift/hold
  Outcome outcome = Outcome::kStable;
  double rotation_rad = 0.0;      // ΔR at the end of the test [rad]; NaN if absent or null
  double max_rotation_rad = 0.0;  // max ΔR over the test [rad]; NaN if absent or null
  double slip_m = 0.0;            // translational slip in G [m]; NaN if absent or null
  int line = 0;                   // 1-based line number in its file
};

// Reads a graspscore.rollout/1 JSON-lines file. Blank lines are skipped; a line may carry
// "schema" (checked when present); a line with "schema" and no "grasp_id" is a header.
// Errors name the file and the line.
std::vector<RolloutRecord> ReadRollouts(const std::string& path);

struct PairingOptions {
  bool slipped_is_unstable = true;  // false: slipped rollouts are excluded, not labelled
};

// Rollouts counted by test and outcome (every record read, excluded ones included).
using OutcomeCounts = std::array<std::array<int, kNumOutcomes>, kNumTestKinds>;

// Labelled examples from one analysis and its rollouts.
struct Pairing {
  std::vector<LabelledExample> examples;
  OutcomeCounts outcomes{};
  int excluded = 0;  // infeasible + sim_error (+ slipped when excluded)
};

// Pairs rollouts with the analysis' torques. The fold key of the examples is the
// analysis' object name (`analysis_where` when the name is empty); `analysis_where` and
// `rollouts_where` name the files in errors. A grasp_id missing from the analysis is an
// InputError naming the rollouts file, the line and the id.
Pairing PairRollouts(const Analysis& analysis, const std::string& analysis_where,
                     const std::vector<RolloutRecord>& rollouts,
                     const std::string& rollouts_where, const PairingOptions& options);

// Reads an analysis file and a rollouts file and pairs them.
Pairing PairFiles(const std::string& analysis_path, const std::string& rollouts_path,
                  const PairingOptions& options);

// {lift: {stable: n, rotated: n, ...}, hold: ..., slide: ...}.
nlohmann::json OutcomeCountsToJson(const OutcomeCounts& counts);

}  // namespace graspscore

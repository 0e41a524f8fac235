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

// One line of a graspscore.rollout/1 file of a lift, hold or slide test.
struct RolloutRecord {
  std::string grasp_id;
  TestKind test = TestKind::kLift;
  double direction_deg = 0.0;     // slide direction θ from world +x [deg]; 0 for lift/hold
  Outcome outcome = Outcome::kStable;
  double rotation_rad = 0.0;      // ΔR at the end of the test [rad]; NaN if absent or null
  double max_rotation_rad = 0.0;  // max ΔR over the test [rad]; NaN if absent or null
  double slip_m = 0.0;            // translational slip in G [m]; NaN if absent or null
  std::string object;             // the record's "object" ("" when absent)
  int line = 0;                   // 1-based line number in its file
};

// What a critical-load ramp of the validator's `critical` test ramped.
enum class CriticalLoadKind { kWeight = 0, kCouple = 1, kFriction = 2 };

// "weight" | "couple" | "friction".
const char* CriticalLoadName(CriticalLoadKind k);
std::optional<CriticalLoadKind> ParseCriticalLoad(std::string_view name);

// The unit axis in G of a couple named "+x", "-y", ... (about one axis of G) or "+x+y",
// "-y+z", ... (a diagonal between two axes); nullopt for any other name.
std::optional<Eigen::Vector3d> CoupleAxis(std::string_view name);

// The name of the couple about sign_a·axis_a (and + sign_b·axis_b when axis_b ≥ 0).
std::string CoupleName(int axis_a, int sign_a, int axis_b = -1, int sign_b = 1);

// One line of a graspscore.rollout/1 file of the `critical` test.
struct CriticalRecord {
  std::string grasp_id;
  CriticalLoadKind load = CriticalLoadKind::kWeight;
  std::string couple;             // couple: its name ("+x", "-y+z", ...)
  int axis = -1;                  // couple: about ±axis of G (0, 1, 2); −1 for a diagonal and other loads
  int sign = 1;                   // couple about one axis: +1 or −1
  double direction_deg = 0.0;     // friction: slide direction θ [deg]
  Censoring censoring = Censoring::kNone;
  Outcome outcome = Outcome::kStable;  // what the onset was (rotated, slipped, dropped), or
                                       // stable when held, infeasible / sim_error
  double value = 0.0;             // weight: multiple of m·g; couple: |couple| [N·m]; friction: μ_t
  double value_prev = 0.0;        // the ramp's value one step before
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();       // about the pivot at onset [N·m]
  Eigen::Vector3d tau_prev_G = Eigen::Vector3d::Zero();  // one step before [N·m]
  Eigen::Vector3d pivot_G = Eigen::Vector3d::Zero();     // the pads' contact midpoint in the simulation [m]
  std::string object;
  int line = 0;
};

// A rollouts file: the test records and the critical-load records.
struct RolloutFile {
  std::vector<RolloutRecord> records;
  std::vector<CriticalRecord> critical;
};

// Reads a graspscore.rollout/1 JSON-lines file. Blank lines are skipped; a line may carry
// "schema" (checked when present); a line with "schema" and no "grasp_id" is a header. A
// record that repeats an earlier one's grasp, test and direction (or ramp) is an error.
// Errors name the file and the line. `path` must be a regular file.
RolloutFile ReadRolloutFile(const std::string& path);

// The test records of ReadRolloutFile.
std::vector<RolloutRecord> ReadRollouts(const std::string& path);

struct PairingOptions {
  bool slipped_is_unstable = true;  // false: slipped rollouts are excluded, not labelled
};

// Rollouts counted by test and outcome (every record read, excluded ones included).
using OutcomeCounts = std::array<std::array<int, kNumOutcomes>, kNumTestKinds>;

// Labelled examples and critical loads from one analysis and its rollouts.
struct Pairing {
  CalibrationData data;
  OutcomeCounts outcomes{};
  int excluded = 0;  // infeasible + sim_error (+ slipped when excluded)
};

// Pairs rollouts with the analysis' loads under the analysis' model. The fold key of the
// examples is the analysis' object name (`analysis_where` when the name is empty);
// `analysis_where` and `rollouts_where` name the files in errors. A grasp_id missing from
// the analysis, or a record of another object, is an InputError naming the rollouts file,
// the line and the value.
Pairing PairRollouts(const Analysis& analysis, const std::string& analysis_where,
                     const RolloutFile& rollouts, const std::string& rollouts_where,
                     const PairingOptions& options);

// Appends b's data to a's.
void Append(CalibrationData& a, const CalibrationData& b);

// Reads an analysis file and a rollouts file and pairs them.
Pairing PairFiles(const std::string& analysis_path, const std::string& rollouts_path,
                  const PairingOptions& options);

// {lift: {stable: n, rotated: n, ...}, hold: ..., slide: ...}.
nlohmann::json OutcomeCountsToJson(const OutcomeCounts& counts);

}  // namespace graspscore

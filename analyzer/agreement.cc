#include "analyzer/agreement.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <unordered_map>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/torque.h"

namespace graspscore {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kStable: return "stable";
    case Outcome::kRotated: return "rotated";
    case Outcome::kSlipped: return "slipped";
    case Outcome::kDropped: return "dropped";
    case Outcome::kInfeasible: return "infeasible";
    case Outcome::kSimError: return "sim_error";
  }
  return "?";
}

std::optional<Outcome> ParseOutcome(std::string_view name) {
  for (int i = 0; i < kNumOutcomes; ++i)
    if (name == OutcomeName(static_cast<Outcome>(i))) return static_cast<Outcome>(i);
  return std::nullopt;
}

namespace {

// j[key] as a number; NaN when absent or null.
double OptionalNumber(const nlohmann::json& j, const std::string& key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!it->is_number()) ThrowInput(where, key, "expected a number, got " + it->dump());
  return it->get<double>();
}

// j[key] as a string, else InputError naming the accepted values.
std::string RequireString(const nlohmann::json& j, const std::string& key,
                          const std::string& where, const std::string& accepted) {
  const auto& v = Require(j, key, where, "");
  if (!v.is_string()) ThrowInput(where, key, "expected " + accepted + ", got " + v.dump());
  return v.get<std::string>();
}

RolloutRecord RecordFromJson(const nlohmann::json& j, const std::string& where) {
  RolloutRecord r;
  const auto& id = Require(j, "grasp_id", where, "");
  if (!id.is_string() && !id.is_number_integer())
    ThrowInput(where, "grasp_id", "expected a string, got " + id.dump());
  r.grasp_id = id.is_string() ? id.get<std::string>() : id.dump();  // as ReadAnalysis does
  const char* tests = "\"lift\", \"hold\" or \"slide\"";
  const std::string test = RequireString(j, "test", where, tests);
  const auto kind = ParseTestKind(test);
  if (!kind) ThrowInput(where, "test", std::string("expected ") + tests + ", got \"" + test + "\"");
  r.test = *kind;
  const char* outcomes =
      "\"stable\", \"rotated\", \"slipped\", \"dropped\", \"infeasible\" or \"sim_error\"";
  const std::string outcome = RequireString(j, "outcome", where, outcomes);
  const auto o = ParseOutcome(outcome);
  if (!o) ThrowInput(where, "outcome", std::string("expected ") + outcomes + ", got \"" + outcome + "\"");
  r.outcome = *o;
  if (r.test == TestKind::kSlide) {
    const auto& d = Require(j, "direction_deg", where, "");
    if (!d.is_number() || !std::isfinite(d.get<double>()))
      ThrowInput(where, "direction_deg", "expected a finite number for a slide, got " + d.dump());
    r.direction_deg = d.get<double>();
  }
  r.rotation_rad = OptionalNumber(j, "rotation_rad", where);
  r.max_rotation_rad = OptionalNumber(j, "max_rotation_rad", where);
  r.slip_m = OptionalNumber(j, "slip_m", where);
  return r;
}

}  // namespace

std::vector<RolloutRecord> ReadRollouts(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInput(path, "", "cannot open file");
  std::vector<RolloutRecord> records;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": line " + std::to_string(line);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      ThrowInput(where, "", std::string("malformed JSON: ") + e.what());
    }
    if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
    if (j.contains("schema")) {
      CheckSchema(j, "graspscore.rollout/1", where);
      if (!j.contains("grasp_id")) continue;  // header line
    }
    RolloutRecord r = RecordFromJson(j, where);
    r.line = line;
    records.push_back(std::move(r));
  }
  return records;
}

Pairing PairRollouts(const Analysis& analysis, const std::string& analysis_where,
                     const std::vector<RolloutRecord>& rollouts,
                     const std::string& rollouts_where, const PairingOptions& options) {
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < analysis.grasps.size(); ++i) index.emplace(analysis.grasps[i].grasp.id, i);
  const TorqueScene scene = SceneOf(analysis);
  const Eigen::Vector3d p_WC = scene.X_WO * scene.p_OC;
  const std::string object = analysis.object_name.empty() ? analysis_where : analysis.object_name;
  Pairing p;
  for (const RolloutRecord& r : rollouts) {
    const auto it = index.find(r.grasp_id);
    if (it == index.end())
      ThrowInput(rollouts_where + ": line " + std::to_string(r.line), "grasp_id",
                 "\"" + r.grasp_id + "\" is not a grasp of the analysis " + analysis_where);
    ++p.outcomes[static_cast<size_t>(r.test)][static_cast<size_t>(r.outcome)];
    const bool excluded = r.outcome == Outcome::kInfeasible || r.outcome == Outcome::kSimError ||
                          (r.outcome == Outcome::kSlipped && !options.slipped_is_unstable);
    if (excluded) {
      ++p.excluded;
      continue;
    }
    const Pose X_WG = scene.X_WO * analysis.grasps[it->second].grasp.X_OG;
    LabelledExample e;
    e.object = object;
    e.test = r.test;
    e.grasp_id = r.grasp_id;
    e.stable = r.outcome == Outcome::kStable;
    e.slipped = r.outcome == Outcome::kSlipped;
    if (r.test == TestKind::kSlide) {
      e.direction_deg = r.direction_deg;
      e.tau_G = SlideTorque_G(X_WG, p_WC, scene.mass_kg, scene.table_friction,
                              r.direction_deg * std::numbers::pi / 180.0);
    } else {
      e.tau_G = LiftTorque_G(X_WG, p_WC, scene.mass_kg);  // hold: the same gravity torque
    }
    p.examples.push_back(std::move(e));
  }
  return p;
}

Pairing PairFiles(const std::string& analysis_path, const std::string& rollouts_path,
                  const PairingOptions& options) {
  const Analysis analysis = ReadAnalysis(analysis_path);
  return PairRollouts(analysis, analysis_path, ReadRollouts(rollouts_path), rollouts_path,
                      options);
}

nlohmann::json OutcomeCountsToJson(const OutcomeCounts& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (int t = 0; t < kNumTestKinds; ++t) {
    nlohmann::json per = nlohmann::json::object();
    for (int o = 0; o < kNumOutcomes; ++o)
      per[OutcomeName(static_cast<Outcome>(o))] =
          counts[static_cast<size_t>(t)][static_cast<size_t>(o)];
    j[TestKindName(static_cast<TestKind>(t))] = std::move(per);
  }
  return j;
}

}  // namespace graspscore

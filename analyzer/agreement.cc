#include "analyzer/agreement.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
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

Eigen::Vector3d OptionalVec3(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j[key].is_null()) return Eigen::Vector3d::Zero();
  return Vec3FromJson(j[key], where, key);
}

Outcome OutcomeField(const nlohmann::json& j, const std::string& where) {
  const char* outcomes =
      "\"stable\", \"rotated\", \"slipped\", \"dropped\", \"infeasible\" or \"sim_error\"";
  const std::string outcome = RequireString(j, "outcome", where, outcomes);
  const auto o = ParseOutcome(outcome);
  if (!o) ThrowInput(where, "outcome", std::string("expected ") + outcomes + ", got \"" + outcome + "\"");
  return *o;
}

std::string GraspIdField(const nlohmann::json& j, const std::string& where) {
  const auto& id = Require(j, "grasp_id", where, "");
  if (!id.is_string() && !id.is_number_integer())
    ThrowInput(where, "grasp_id", "expected a string, got " + id.dump());
  return id.is_string() ? id.get<std::string>() : id.dump();  // as ReadAnalysis does
}

double FiniteNumber(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto& v = Require(j, key, where, "");
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    ThrowInput(where, key, "expected a finite number, got " + v.dump());
  return v.get<double>();
}

CriticalRecord CriticalFromJson(const nlohmann::json& j, const std::string& where) {
  CriticalRecord r;
  r.grasp_id = GraspIdField(j, where);
  r.object = String(j, "object", where, "");
  const char* loads = "\"weight\", \"couple\" or \"friction\"";
  const std::string load = RequireString(j, "load", where, loads);
  const auto kind = ParseCriticalLoad(load);
  if (!kind) ThrowInput(where, "load", std::string("expected ") + loads + ", got \"" + load + "\"");
  r.load = *kind;
  if (r.load == CriticalLoadKind::kCouple) {
    r.couple = RequireString(j, "axis", where, "a couple axis (\"+x\", \"-y\", \"+x-z\", ...)");
    if (!CoupleAxis(r.couple))
      ThrowInput(where, "axis", "expected \"+x\", \"-x\", ..., \"-z\" or a diagonal such as \"+x-y\", got \"" +
                                    r.couple + "\"");
    if (r.couple.size() == 2) {
      r.sign = r.couple[0] == '+' ? 1 : -1;
      r.axis = r.couple[1] - 'x';
    }
  }
  if (r.load == CriticalLoadKind::kFriction) r.direction_deg = FiniteNumber(j, "direction_deg", where);
  r.outcome = OutcomeField(j, where);
  const std::string censoring = RequireString(j, "censoring", where, "\"none\", \"held\" or \"below\"");
  const auto c = ParseCensoring(censoring);
  if (!c) ThrowInput(where, "censoring", "expected \"none\", \"held\" or \"below\", got \"" + censoring + "\"");
  r.censoring = *c;
  if (r.outcome == Outcome::kInfeasible || r.outcome == Outcome::kSimError) return r;
  r.value = FiniteNumber(j, "value", where);
  r.value_prev = FiniteNumber(j, "value_prev", where);
  r.tau_G = OptionalVec3(j, "tau_G", where);
  r.tau_prev_G = OptionalVec3(j, "tau_prev_G", where);
  r.pivot_G = OptionalVec3(j, "pivot_G", where);
  return r;
}

RolloutRecord RecordFromJson(const nlohmann::json& j, const std::string& where) {
  RolloutRecord r;
  r.grasp_id = GraspIdField(j, where);
  r.object = String(j, "object", where, "");
  const char* tests = "\"lift\", \"hold\", \"slide\" or \"critical\"";
  const std::string test = RequireString(j, "test", where, tests);
  const auto kind = ParseTestKind(test);
  if (!kind) ThrowInput(where, "test", std::string("expected ") + tests + ", got \"" + test + "\"");
  r.test = *kind;
  r.outcome = OutcomeField(j, where);
  if (r.test == TestKind::kSlide) r.direction_deg = FiniteNumber(j, "direction_deg", where);
  r.rotation_rad = OptionalNumber(j, "rotation_rad", where);
  r.max_rotation_rad = OptionalNumber(j, "max_rotation_rad", where);
  r.slip_m = OptionalNumber(j, "slip_m", where);
  return r;
}

// The key that makes a record unique within a file.
std::string KeyOf(const RolloutRecord& r) {
  return r.grasp_id + "|" + TestKindName(r.test) + "|" +
         (r.test == TestKind::kSlide ? FormatNumber(r.direction_deg) : std::string());
}

std::string KeyOf(const CriticalRecord& r) {
  return r.grasp_id + "|critical|" + CriticalLoadName(r.load) + "|" + r.couple + "|" +
         (r.load == CriticalLoadKind::kFriction ? FormatNumber(r.direction_deg) : std::string());
}

}  // namespace

std::optional<Eigen::Vector3d> CoupleAxis(std::string_view name) {
  if (name.size() != 2 && name.size() != 4) return std::nullopt;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < name.size(); i += 2) {
    const char s = name[i], a = name[i + 1];
    if ((s != '+' && s != '-') || a < 'x' || a > 'z' || v[a - 'x'] != 0) return std::nullopt;
    v[a - 'x'] = s == '+' ? 1 : -1;
  }
  return v.normalized();
}

std::string CoupleName(int axis_a, int sign_a, int axis_b, int sign_b) {
  std::string n{sign_a < 0 ? '-' : '+', static_cast<char>('x' + axis_a)};
  if (axis_b >= 0) n += std::string{sign_b < 0 ? '-' : '+', static_cast<char>('x' + axis_b)};
  return n;
}

const char* CriticalLoadName(CriticalLoadKind k) {
  switch (k) {
    case CriticalLoadKind::kWeight: return "weight";
    case CriticalLoadKind::kCouple: return "couple";
    case CriticalLoadKind::kFriction: return "friction";
  }
  return "?";
}

std::optional<CriticalLoadKind> ParseCriticalLoad(std::string_view name) {
  for (auto k : {CriticalLoadKind::kWeight, CriticalLoadKind::kCouple, CriticalLoadKind::kFriction})
    if (name == CriticalLoadName(k)) return k;
  return std::nullopt;
}

RolloutFile ReadRolloutFile(const std::string& path) {
  CheckRegularFile(path);
  std::ifstream in(path);
  if (!in) ThrowInput(path, "", "cannot open file");
  RolloutFile file;
  std::set<std::string> seen;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": line " + std::to_string(line);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, out_of_range (1e999)
      ThrowInput(where, "", std::string("malformed JSON: ") + e.what());
    }
    if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
    if (j.contains("schema")) {
      CheckSchema(j, "graspscore.rollout/1", where);
      if (!j.contains("grasp_id")) continue;  // header line
    }
    std::string key;
    if (String(j, "test", where, "") == "critical") {
      CriticalRecord r = CriticalFromJson(j, where);
      r.line = line;
      key = KeyOf(r);
      file.critical.push_back(std::move(r));
    } else {
      RolloutRecord r = RecordFromJson(j, where);
      r.line = line;
      key = KeyOf(r);
      file.records.push_back(std::move(r));
    }
    if (!seen.insert(key).second)
      ThrowInput(where, "", "repeats an earlier record of the same grasp and test (" + key + ")");
  }
  return file;
}

std::vector<RolloutRecord> ReadRollouts(const std::string& path) { return ReadRolloutFile(path).records; }

namespace {

// The analysis' grasp index of a record's grasp id; InputError naming the record otherwise.
size_t GraspOf(const std::unordered_map<std::string, size_t>& index, const std::string& grasp_id,
               const std::string& record_object, int line, const Analysis& analysis,
               const std::string& analysis_where, const std::string& rollouts_where) {
  const std::string where = rollouts_where + ": line " + std::to_string(line);
  if (!record_object.empty() && !analysis.object_name.empty() && record_object != analysis.object_name)
    ThrowInput(where, "object", "\"" + record_object + "\" is not the object of the analysis " +
                                    analysis_where + " (\"" + analysis.object_name + "\")");
  const auto it = index.find(grasp_id);
  if (it == index.end())
    ThrowInput(where, "grasp_id", "\"" + grasp_id + "\" is not a grasp of the analysis " + analysis_where);
  return it->second;
}


}  // namespace

Pairing PairRollouts(const Analysis& analysis, const std::string& analysis_where,
                     const RolloutFile& rollouts, const std::string& rollouts_where,
                     const PairingOptions& options) {
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < analysis.grasps.size(); ++i) index.emplace(analysis.grasps[i].grasp.id, i);
  const TorqueScene scene = SceneOf(analysis);
  const std::string object = analysis.object_name.empty() ? analysis_where : analysis.object_name;
  Pairing p;
  for (const RolloutRecord& r : rollouts.records) {
    const GraspAnalysis& g = analysis.grasps[GraspOf(index, r.grasp_id, r.object, r.line, analysis,
                                                     analysis_where, rollouts_where)];
    ++p.outcomes[static_cast<size_t>(r.test)][static_cast<size_t>(r.outcome)];
    const bool excluded = r.outcome == Outcome::kInfeasible || r.outcome == Outcome::kSimError ||
                          (r.outcome == Outcome::kSlipped && !options.slipped_is_unstable);
    if (excluded) {
      ++p.excluded;
      continue;
    }
    LabelledExample e;
    e.object = object;
    e.test = r.test;
    e.grasp_id = r.grasp_id;
    e.features = g.features;
    e.stable = r.outcome == Outcome::kStable;
    e.slipped = r.outcome == Outcome::kSlipped;
    if (r.test == TestKind::kSlide) {
      e.direction_deg = r.direction_deg;
      e.table_friction = scene.table_friction;
      const SlideDirection d = AnalyzeSlideDirection(scene, g.grasp.X_OG, LoadPointOf(g),
                                                     r.direction_deg * std::numbers::pi / 180.0);
      e.tau_G = d.tau_G;
      e.wedge_friction = d.wedge_friction;
      e.pitch_axis_G = d.pitch_axis_G;
      e.jam_weight_Nm = d.jam_weight_Nm;
    } else {
      e.tau_G = AnalyzeLift(scene, g.grasp.X_OG, LoadPointOf(g)).tau_G;  // hold: the same gravity torque
    }
    p.data.examples.push_back(std::move(e));
  }
  for (const CriticalRecord& r : rollouts.critical) {
    const GraspAnalysis& g = analysis.grasps[GraspOf(index, r.grasp_id, r.object, r.line, analysis,
                                                     analysis_where, rollouts_where)];
    if (r.outcome == Outcome::kInfeasible || r.outcome == Outcome::kSimError) continue;
    if (r.load == CriticalLoadKind::kFriction) {
      CriticalSlide c;
      c.object = object;
      c.grasp_id = r.grasp_id;
      c.direction_deg = r.direction_deg;
      c.friction = r.value;
      c.friction_prev = r.value_prev;
      c.censoring = r.censoring;
      c.critical_friction = AnalyzeSlideDirection(scene, g.grasp.X_OG, LoadPointOf(g),
                                                  r.direction_deg * std::numbers::pi / 180.0)
                                .critical_friction;
      p.data.slides.push_back(std::move(c));
      continue;
    }
    CriticalLoad c;
    c.object = object;
    c.grasp_id = r.grasp_id;
    c.axis = r.load == CriticalLoadKind::kCouple ? r.axis : -1;
    c.tau_G = r.tau_G;
    c.tau_prev_G = r.tau_prev_G;
    c.censoring = r.censoring;
    c.slipped = r.outcome == Outcome::kSlipped || r.outcome == Outcome::kDropped;
    c.features = g.features;
    p.data.loads.push_back(std::move(c));
  }
  return p;
}

void Append(CalibrationData& a, const CalibrationData& b) {
  a.examples.insert(a.examples.end(), b.examples.begin(), b.examples.end());
  a.loads.insert(a.loads.end(), b.loads.begin(), b.loads.end());
  a.slides.insert(a.slides.end(), b.slides.begin(), b.slides.end());
}

Pairing PairFiles(const std::string& analysis_path, const std::string& rollouts_path,
                  const PairingOptions& options) {
  const Analysis analysis = ReadAnalysis(analysis_path);
  return PairRollouts(analysis, analysis_path, ReadRolloutFile(rollouts_path), rollouts_path, options);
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

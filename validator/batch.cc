#include "validator/batch.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analyzer/command_files.h"
#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/parallel.h"

namespace graspscore {
namespace {

std::string DirectionText(std::optional<double> direction_deg) {
  if (!direction_deg) return "";
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << *direction_deg;
  return s.str();
}

}  // namespace

std::string RecordKey(const std::string& grasp_id, TestKind test,
                      std::optional<double> direction_deg) {
  return grasp_id + '\x1f' + TestKindName(test) + '\x1f' + DirectionText(direction_deg);
}

std::optional<double> DirectionDeg(const TestSpec& t) {
  if (t.kind != TestKind::kSlide || t.directions <= 0) return std::nullopt;
  return 360.0 * t.direction_index / t.directions;
}

std::string CriticalKey(const std::string& grasp_id, CriticalLoadKind load, const std::string& couple,
                        std::optional<double> direction_deg) {
  return grasp_id + '\x1f' + "critical" + '\x1f' + CriticalLoadName(load) + '\x1f' + couple + '\x1f' +
         DirectionText(direction_deg);
}

std::string TestKey(const std::string& grasp_id, const TestSpec& t) {
  if (t.acronym) return grasp_id + '\x1f' + "acronym" + '\x1f';
  if (!t.critical) return RecordKey(grasp_id, t.kind, DirectionDeg(t));
  const CriticalSpec& c = *t.critical;
  return CriticalKey(grasp_id, c.load, c.couple, c.load == CriticalLoadKind::kFriction ? DirectionDeg(t) : std::nullopt);
}

std::string RecordKey(const RolloutResult& r) { return TestKey(r.grasp_id, r.test); }

namespace {

nlohmann::json CriticalToJson(const RolloutResult& r, const RecordContext& context) {
  const CriticalSpec& spec = *r.test.critical;
  const CriticalResult& c = r.critical ? *r.critical : CriticalResult{};
  nlohmann::json j;
  j["schema"] = "graspscore.rollout/1";
  j["grasp_id"] = r.grasp_id;
  j["test"] = "critical";
  j["load"] = CriticalLoadName(spec.load);
  if (spec.load == CriticalLoadKind::kCouple) j["axis"] = spec.couple;
  const std::optional<double> deg = DirectionDeg(r.test);
  if (spec.load == CriticalLoadKind::kFriction) j["direction_deg"] = deg ? *deg : 0.0;
  j["outcome"] = OutcomeName(r.outcome);
  j["censoring"] = CensoringName(c.censoring);
  j["reason"] = r.reason;
  j["value"] = c.value;
  j["value_prev"] = c.value_prev;
  j["unit"] = spec.load == CriticalLoadKind::kWeight ? "m*g" : spec.load == CriticalLoadKind::kCouple ? "N*m" : "mu";
  j["tau_G"] = Vec3ToJson(c.tau_G);
  j["tau_prev_G"] = Vec3ToJson(c.tau_prev_G);
  j["pivot_G"] = r.pivot_G.allFinite() ? Vec3ToJson(r.pivot_G) : nlohmann::json(nullptr);
  j["steps"] = r.steps;
  j["pre_steps"] = r.pre_steps;
  j["opening_m"] = r.opening_m;
  j["object"] = context.object;
  j["pad_model"] = context.pad_model;
  j["seed"] = context.seed;
  if (r.label) j["label"] = *r.label;
  j["wall_ms"] = r.wall_ms;
  return j;
}

}  // namespace

nlohmann::json RolloutToJson(const RolloutResult& r, const RecordContext& context) {
  if (r.test.critical) return CriticalToJson(r, context);
  nlohmann::json j;
  j["schema"] = "graspscore.rollout/1";
  j["grasp_id"] = r.grasp_id;
  j["test"] = r.test.acronym ? "acronym" : TestKindName(r.test.kind);
  const std::optional<double> deg = DirectionDeg(r.test);
  j["direction_deg"] = deg ? nlohmann::json(*deg) : nlohmann::json(nullptr);
  j["direction_index"] = deg ? nlohmann::json(r.test.direction_index) : nlohmann::json(nullptr);
  j["directions"] = deg ? nlohmann::json(r.test.directions) : nlohmann::json(nullptr);
  j["outcome"] = OutcomeName(r.outcome);
  j["reason"] = r.reason;
  j["rotation_rad"] = r.rotation_rad;
  j["max_rotation_rad"] = r.max_rotation_rad;
  j["slip_m"] = r.slip_m;
  j["max_slip_m"] = r.max_slip_m;
  j["stability"] = r.stability;
  j["decided_at_s"] = r.decided_at_s >= 0 ? nlohmann::json(r.decided_at_s) : nlohmann::json(nullptr);
  j["steps"] = r.steps;
  j["pre_steps"] = r.pre_steps;
  j["opening_m"] = r.opening_m;
  j["contacts"] = {{"pad_plus_end", r.contacts.pad_plus_end},
                   {"pad_minus_end", r.contacts.pad_minus_end},
                   {"lost_pad", r.contacts.lost_pad},
                   {"palm", r.contacts.palm},
                   {"gripper_table", r.contacts.gripper_table}};
  j["pivot_G"] = r.pivot_G.allFinite() ? Vec3ToJson(r.pivot_G) : nlohmann::json(nullptr);
  j["object"] = context.object;
  j["pad_model"] = context.pad_model;
  j["seed"] = context.seed;
  if (r.label) j["label"] = *r.label;
  j["wall_ms"] = r.wall_ms;
  return j;
}

namespace {

// The key of one complete record line (nullopt for a header line).
std::optional<std::string> KeyOfLine(const nlohmann::json& j, const std::string& where) {
  if (j.contains("schema")) CheckSchema(j, "graspscore.rollout/1", where);
  if (!j.contains("grasp_id")) return std::nullopt;  // a header line
  const nlohmann::json& id = j["grasp_id"];
  const std::string grasp = id.is_string() ? id.get<std::string>() : id.dump();
  const std::string test = RequiredString(j, "test", where);
  if (test == "acronym") return TestKey(grasp, TestSpec{TestKind::kHold, -1, 0, 0, std::nullopt, true});
  if (test == "critical") {
    const auto load = ParseCriticalLoad(String(j, "load", where, ""));
    if (!load) ThrowInput(where, "load", "expected \"weight\", \"couple\" or \"friction\"");
    std::string couple;
    if (*load == CriticalLoadKind::kCouple) {
      couple = String(j, "axis", where, "");
      if (!CoupleAxis(couple))
        ThrowInput(where, "axis", "expected a couple axis (\"+x\", ..., \"+x-y\"), got \"" + couple + "\"");
    }
    std::optional<double> deg;
    if (*load == CriticalLoadKind::kFriction) deg = Number(j, "direction_deg", where, 0.0);
    return CriticalKey(grasp, *load, couple, deg);
  }
  const auto kind = ParseTestKind(test);
  if (!kind) ThrowInput(where, "test", "expected \"lift\", \"hold\" or \"slide\", got \"" + test + "\"");
  std::optional<double> deg;
  if (*kind == TestKind::kSlide) deg = RequiredNumber(j, "direction_deg", where);
  return RecordKey(grasp, *kind, deg);
}

}  // namespace

std::vector<RolloutRecord> RolloutRecords(const std::vector<RolloutResult>& results) {
  std::vector<RolloutRecord> records;
  records.reserve(results.size());
  for (const RolloutResult& r : results) {
    RolloutRecord rec;
    rec.grasp_id = r.grasp_id;
    rec.test = r.test.kind;
    rec.direction_deg = DirectionDeg(r.test).value_or(0.0);
    rec.outcome = r.outcome;
    rec.rotation_rad = r.rotation_rad;
    rec.max_rotation_rad = r.max_rotation_rad;
    rec.slip_m = r.slip_m;
    rec.line = static_cast<int>(records.size()) + 1;
    records.push_back(std::move(rec));
  }
  return records;
}

std::set<std::string> ReadDoneKeys(const std::string& path) {
  std::set<std::string> keys;
  if (!std::filesystem::exists(path)) return keys;
  ForEachJsonLine(path, PartialLine::kRemoveFromFile,
                  [&](const nlohmann::json& j, int, const std::string& where) {
                    if (auto key = KeyOfLine(j, where)) keys.insert(*key);
                  });
  return keys;
}

BatchSummary RunBatch(const Scene& scene, const ValidatorParams& params,
                      const std::vector<Grasp>& grasps, const BatchOptions& options,
                      const std::function<void(const RolloutResult&)>& sink) {
  CheckValidatorParams(params, "validator parameters");
  const auto start = std::chrono::steady_clock::now();
  const size_t n = grasps.size();

  // Which tests of each grasp still need to run.
  std::vector<std::vector<TestSpec>> todo(n);
  BatchSummary summary;
  std::int64_t total = 0;
  for (size_t i = 0; i < n; ++i) {
    for (const TestSpec& t : options.tests) {
      if (options.skip.count(TestKey(grasps[i].id, t)))
        ++summary.skipped;
      else
        todo[i].push_back(t);
    }
    total += static_cast<std::int64_t>(todo[i].size());
  }

  std::vector<std::vector<RolloutResult>> results(n);
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(std::max<size_t>(n, 1))));
  std::vector<std::unique_ptr<RolloutRunner>> runners(static_cast<size_t>(threads));  // one per worker
  BatchProgress progress;
  progress.grasps_total = static_cast<int>(n);
  progress.rollouts_total = total;
  RunInOrder(
      n, threads,
      [&](size_t i, int worker) {
        std::unique_ptr<RolloutRunner>& runner = runners[static_cast<size_t>(worker)];
        if (!runner) runner = std::make_unique<RolloutRunner>(scene, params);
        if (todo[i].empty()) return;
        const bool prepare = std::any_of(todo[i].begin(), todo[i].end(), [](const TestSpec& t) { return !t.acronym; });
        const PreparedGrasp prepared = prepare ? runner->Prepare(grasps[i], options.seed) : PreparedGrasp{};
        for (const TestSpec& t : todo[i])
          results[i].push_back(t.acronym ? runner->RunAcronym(grasps[i], options.seed) : runner->Run(prepared, t));
      },
      [&](size_t i) {  // hands the results to the sink in order as they complete
        const std::vector<RolloutResult> batch = std::move(results[i]);
        for (const RolloutResult& r : batch) sink(r);
        summary.rollouts += static_cast<std::int64_t>(batch.size());
        progress.grasps_done = static_cast<int>(i + 1);
        progress.rollouts_done = summary.rollouts;
        progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (options.progress) options.progress(progress);
      });
  std::int64_t steps = 0;
  for (const auto& runner : runners)
    if (runner) steps += runner->total_steps();
  summary.steps = steps;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

nlohmann::json RolloutsHeader(const Scene& scene, const ValidatorParams& params, std::uint64_t seed) {
  const GripperSpec& g = scene.gripper;
  return {{"schema", "graspscore.rollout/1"},
          {"object", scene.object.name},
          {"pad_model", PadModelName(scene.options.pad.model)},
          {"mass_properties", MassSourceName(scene.object.mass_source)},
          {"settle", SettleToJson(scene.settle)},
          {"gripper", {{"name", g.name}, {"grip_force_N", g.grip_force_N}, {"max_opening_m", g.max_opening_m}}},
          {"protocol",
           {{"validator", ValidatorParamsToJson(params)}, {"scene", SceneOptionsToJson(scene.options)}, {"seed", seed}}}};
}

namespace {

// The header fields a resumed file must share with the run resuming it.
constexpr const char* kResumeFields[] = {"object", "pad_model", "mass_properties", "gripper", "protocol"};

// InputError naming the first field of `was` (a file's header) that differs from `now`.
void CheckSameHeader(const nlohmann::json& was, const nlohmann::json& now, const std::string& where) {
  for (const char* key : kResumeFields) {
    if (!was.contains(key))
      ThrowInput(where, key, "missing in this header (a file written before headers named it, now " + Shown(now[key]) +
                                 "): its rollouts cannot be checked against this run; write a new file");
    if (was[key] == now[key]) continue;
    std::string field = key;
    nlohmann::json a = was[key], b = now[key];
    for (const nlohmann::json& op : nlohmann::json::diff(was[key], now[key])) {  // the first differing leaf
      const nlohmann::json::json_pointer at(op.at("path").get<std::string>());
      field += at.to_string();
      a = was[key].contains(at) ? was[key][at] : nlohmann::json("missing");
      b = now[key].contains(at) ? now[key][at] : nlohmann::json("missing");
      break;
    }
    ThrowInput(where, field, "the file's rollouts were run with " + Shown(a) + ", this run has " + Shown(b) +
                                 ": resume only the same run, or write a new file");
  }
}

}  // namespace

std::set<std::string> ResumeKeys(const std::string& path, const nlohmann::json& header) {
  ClaimOutput(path, "--out");
  std::set<std::string> keys;
  if (!std::filesystem::exists(path)) return keys;
  bool headed = false;
  ForEachJsonLine(path, PartialLine::kRemoveFromFile, [&](const nlohmann::json& j, int, const std::string& where) {
    if (!headed) {
      if (!j.contains("schema") || j.contains("grasp_id"))
        ThrowInput(where, "schema", "no header line before the records: its rollouts cannot be checked against this run");
      CheckSameHeader(j, header, where);
      headed = true;
      return;
    }
    if (auto key = KeyOfLine(j, where)) keys.insert(*key);
  });
  return keys;
}

BatchSummary RunBatchToFile(const Scene& scene, const ValidatorParams& params,
                            const std::vector<Grasp>& grasps, BatchOptions options,
                            const std::string& path, bool resume,
                            const std::function<void(const RolloutResult&)>& also) {
  const nlohmann::json header = RolloutsHeader(scene, params, options.seed);
  const bool append = resume && std::filesystem::exists(path);
  if (append) options.skip = ResumeKeys(path, header);
  JsonLinesWriter writer(path, append);
  if (!append || std::filesystem::file_size(path) == 0) writer.Write(header);
  const RecordContext context{scene.object.name, PadModelName(scene.options.pad.model), options.seed};
  return RunBatch(scene, params, grasps, options, [&](const RolloutResult& r) {
    writer.Write(RolloutToJson(r, context));
    if (also) also(r);
  });
}

}  // namespace graspscore

#include "validator/probe.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/mass_properties.h"
#include "validator/batch.h"

namespace graspscore {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// The probe's ramps in canonical order.
std::vector<CriticalSpec> RampsOf(const ProbeParams& p) {
  std::vector<CriticalSpec> out;
  for (int a = 0; a < 3; ++a) {
    if (!p.axes[static_cast<size_t>(a)]) continue;
    out.push_back({CriticalLoadKind::kCouple, a, 1, CoupleName(a, 1)});
    if (p.both_signs) out.push_back({CriticalLoadKind::kCouple, a, -1, CoupleName(a, -1)});
  }
  return out;
}

}  // namespace

void CheckProbeParams(const ProbeParams& p, const std::string& where) {
  if (!p.axes[0] && !p.axes[1] && !p.axes[2]) ThrowInput(where, "axes", "names no axis");
}

ProbeParams ProbeParamsFromJson(const nlohmann::json& j, const std::string& where) {
  ProbeParams p;
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
  for (const auto& [k, v] : j.items())
    if (k != "axes" && k != "both_signs") ThrowInput(where, k, "unknown probe parameter");
  if (j.contains("axes")) {
    const nlohmann::json& a = j["axes"];
    if (!a.is_array()) ThrowInput(where, "axes", "expected an array of \"x\", \"y\", \"z\"");
    p.axes = {false, false, false};
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string name = a[k].is_string() ? a[k].get<std::string>() : a[k].dump();
      const auto it = std::find(std::begin(kAxisNames), std::end(kAxisNames), name);
      if (it == std::end(kAxisNames))
        ThrowInput(where, "axes[" + std::to_string(k) + "]", "expected \"x\", \"y\" or \"z\", got " + a[k].dump());
      p.axes[static_cast<size_t>(it - std::begin(kAxisNames))] = true;
    }
  }
  if (j.contains("both_signs")) p.both_signs = RequiredBool(j, "both_signs", where);
  CheckProbeParams(p, where);
  return p;
}

nlohmann::json ProbeParamsToJson(const ProbeParams& p) {
  nlohmann::json axes = nlohmann::json::array();
  for (int a = 0; a < 3; ++a)
    if (p.axes[static_cast<size_t>(a)]) axes.push_back(kAxisNames[a]);
  return {{"axes", axes}, {"both_signs", p.both_signs}};
}

RampResult RampOf(const RolloutResult& r) {
  RampResult out;
  out.axis = r.test.critical->axis;
  out.sign = r.test.critical->sign;
  out.reason = r.reason;
  out.steps = r.steps;
  const CriticalResult c = r.critical.value_or(CriticalResult{});
  out.tau_G = c.tau_G;
  out.onset_Nm = std::abs(c.tau_G[out.axis]);
  out.turned = r.outcome == Outcome::kRotated && c.censoring == Censoring::kNone;
  out.trigger = r.outcome == Outcome::kSimError       ? "sim_error"
                : c.censoring == Censoring::kHeld     ? "cap"
                : c.censoring == Censoring::kBelow    ? "below"
                                                      : OutcomeName(r.outcome);
  return out;
}

GraspProbe ProbeGrasp(RolloutRunner& runner, const Scene& scene, const Grasp& grasp,
                      const ProbeParams& params, std::uint64_t seed) {
  CheckProbeParams(params, "probe parameters");
  const auto start = std::chrono::steady_clock::now();
  GraspProbe out;
  out.object = scene.object.name;
  out.grasp_id = grasp.id;
  const PreparedGrasp prepared = runner.Prepare(grasp, seed);
  out.feasible = prepared.feasible;
  out.outcome = prepared.outcome;
  out.reason = prepared.reason;
  out.opening_m = prepared.opening_m;
  if (prepared.feasible)
    for (const CriticalSpec& spec : RampsOf(params)) {
      TestSpec t;
      t.kind = TestKind::kHold;
      t.critical = spec;
      out.ramps.push_back(RampOf(runner.Run(prepared, t)));
    }
  out.wall_ms = Millis(start);
  return out;
}

void ProbeGrasps(const Scene& scene, const ValidatorParams& validator, const ProbeParams& params,
                 const std::vector<Grasp>& grasps, int threads, std::uint64_t seed,
                 const std::vector<std::string>& skip,
                 const std::function<void(const GraspProbe&)>& sink) {
  CheckProbeParams(params, "probe parameters");
  const std::set<std::string> skipped(skip.begin(), skip.end());
  std::vector<Grasp> todo;
  for (const Grasp& g : grasps)
    if (!skipped.count(g.id)) todo.push_back(g);
  BatchOptions bo;
  bo.threads = threads;
  bo.seed = seed;
  for (const CriticalSpec& spec : RampsOf(params)) {
    TestSpec t;
    t.kind = TestKind::kHold;
    t.critical = spec;
    bo.tests.push_back(t);
  }
  // The probe measures with the ramps (its limits in the gripper specs were measured so).
  ValidatorParams ramps = validator;
  ramps.critical_constant_loads = false;
  // The batch hands the ramps over grasp by grasp, in order.
  GraspProbe current;
  size_t seen = 0;
  RunBatch(scene, ramps, todo, bo, [&](const RolloutResult& r) {
    if (seen == 0) {
      current = GraspProbe{};
      current.object = scene.object.name;
      current.grasp_id = r.grasp_id;
      current.feasible = r.grasped;
      current.outcome = r.grasped ? Outcome::kStable : r.outcome;
      current.reason = r.grasped ? "" : r.reason;
      current.opening_m = r.opening_m;
    }
    if (current.feasible) current.ramps.push_back(RampOf(r));
    current.wall_ms += r.wall_ms;
    if (++seen == bo.tests.size()) {
      sink(current);
      seen = 0;
    }
  });
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::array<AxisSummary, 3> SummarizeProbes(const std::vector<GraspProbe>& probes) {
  std::array<std::vector<double>, 3> values;
  std::array<AxisSummary, 3> out;
  for (const GraspProbe& g : probes) {
    if (!g.feasible) continue;
    for (const RampResult& r : g.ramps) {
      AxisSummary& s = out[static_cast<size_t>(r.axis)];
      if (r.trigger != "rotated" && r.trigger != "cap") {
        ++s.excluded;
        continue;
      }
      values[static_cast<size_t>(r.axis)].push_back(r.onset_Nm);
      s.censored += r.trigger == "cap";
    }
  }
  for (size_t a = 0; a < 3; ++a) {
    AxisSummary& s = out[a];
    s.n = static_cast<int>(values[a].size());
    s.median_Nm = Quantile(values[a], 0.5);
    s.q1_Nm = Quantile(values[a], 0.25);
    s.q3_Nm = Quantile(values[a], 0.75);
    s.min_Nm = Quantile(values[a], 0.0);
    s.max_Nm = Quantile(values[a], 1.0);
  }
  return out;
}

Eigen::Vector3d SummaryMedians(const std::array<AxisSummary, 3>& summary) {
  return {summary[0].median_Nm, summary[1].median_Nm, summary[2].median_Nm};
}

nlohmann::json GraspProbeToJson(const GraspProbe& p) {
  nlohmann::json ramps = nlohmann::json::array();
  for (const RampResult& r : p.ramps)
    ramps.push_back({{"axis", kAxisNames[r.axis]},
                     {"sign", r.sign},
                     {"turned", r.turned},
                     {"trigger", r.trigger},
                     {"reason", r.reason},
                     {"onset_Nm", r.onset_Nm},
                     {"tau_G", Vec3ToJson(r.tau_G)},
                     {"steps", r.steps}});
  return {{"schema", "graspscore.probe/1"},
          {"object", p.object},
          {"grasp_id", p.grasp_id},
          {"feasible", p.feasible},
          {"outcome", OutcomeName(p.outcome)},
          {"reason", p.reason},
          {"opening_m", p.opening_m},
          {"ramps", ramps},
          {"wall_ms", p.wall_ms}};
}

GraspProbe GraspProbeFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object");
  CheckSchema(j, "graspscore.probe/1", where);
  GraspProbe p;
  p.object = RequiredString(j, "object", where);
  p.grasp_id = RequiredString(j, "grasp_id", where);
  p.feasible = RequiredBool(j, "feasible", where);
  const std::string outcome = RequiredString(j, "outcome", where);
  const auto o = ParseOutcome(outcome);
  if (!o) ThrowInput(where, "outcome", "unknown outcome \"" + outcome + "\"");
  p.outcome = *o;
  p.reason = RequiredString(j, "reason", where);
  p.opening_m = RequiredNumber(j, "opening_m", where);
  p.wall_ms = RequiredNumber(j, "wall_ms", where);
  const nlohmann::json& ramps = Require(j, "ramps", where);
  if (!ramps.is_array()) ThrowInput(where, "ramps", "expected an array");
  for (size_t k = 0; k < ramps.size(); ++k) {
    const nlohmann::json& rj = ramps[k];
    const std::string w = where + ": ramps[" + std::to_string(k) + "]";
    RampResult r;
    const std::string axis = RequiredString(rj, "axis", w);
    const auto it = std::find(std::begin(kAxisNames), std::end(kAxisNames), axis);
    if (it == std::end(kAxisNames)) ThrowInput(w, "axis", "expected \"x\", \"y\" or \"z\", got \"" + axis + "\"");
    r.axis = static_cast<int>(it - std::begin(kAxisNames));
    r.sign = RequiredNumber(rj, "sign", w) < 0 ? -1 : 1;
    r.turned = RequiredBool(rj, "turned", w);
    r.trigger = RequiredString(rj, "trigger", w);
    r.reason = RequiredString(rj, "reason", w);
    r.onset_Nm = RequiredNumber(rj, "onset_Nm", w);
    r.tau_G = Vec3FromJson(Require(rj, "tau_G", w), w, "tau_G");
    r.steps = static_cast<int>(RequiredNumber(rj, "steps", w));
    p.ramps.push_back(std::move(r));
  }
  return p;
}

nlohmann::json ProbeSummaryToJson(const std::array<AxisSummary, 3>& summary) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t a = 0; a < 3; ++a) {
    const AxisSummary& s = summary[a];
    j[kAxisNames[a]] = {{"n", s.n},
                        {"censored", s.censored},
                        {"excluded", s.excluded},
                        {"median_Nm", FiniteOrNull(s.median_Nm)},
                        {"min_Nm", FiniteOrNull(s.min_Nm)},
                        {"max_Nm", FiniteOrNull(s.max_Nm)},
                        {"q1_Nm", FiniteOrNull(s.q1_Nm)},
                        {"q3_Nm", FiniteOrNull(s.q3_Nm)}};
  }
  return j;
}

nlohmann::json ProbeReportToJson(const std::vector<GraspProbe>& probes, const GripperSpec& gripper,
                                 const SceneOptions& scene, const ValidatorParams& validator,
                                 const ProbeParams& params) {
  const std::array<AxisSummary, 3> all = SummarizeProbes(probes);
  std::vector<std::string> objects;
  for (const GraspProbe& p : probes)
    if (std::find(objects.begin(), objects.end(), p.object) == objects.end()) objects.push_back(p.object);
  nlohmann::json by_object = nlohmann::json::object();
  for (const std::string& name : objects) {
    std::vector<GraspProbe> mine;
    int feasible = 0;
    for (const GraspProbe& p : probes)
      if (p.object == name) {
        mine.push_back(p);
        feasible += p.feasible ? 1 : 0;
      }
    by_object[name] = {{"grasps", mine.size()}, {"feasible", feasible},
                       {"summary", ProbeSummaryToJson(SummarizeProbes(mine))}};
  }
  nlohmann::json lines = nlohmann::json::array();
  for (const GraspProbe& p : probes) lines.push_back(GraspProbeToJson(p));
  const Eigen::Vector3d medians = SummaryMedians(all);
  nlohmann::json tau = nlohmann::json::array();
  for (int a = 0; a < 3; ++a) tau.push_back(FiniteOrNull(medians[a]));
  return {{"schema", "graspscore.probe_report/1"},
          {"gripper", {{"name", gripper.name}, {"grip_force_N", gripper.grip_force_N}}},
          {"scene", SceneOptionsToJson(scene)},
          {"params", ProbeParamsToJson(params)},
          {"ramp",
           {{"couple_start_Nm", validator.critical_couple_start_Nm},
            {"couple_max_Nm", validator.critical_couple_max_Nm},
            {"time_constant_s", validator.critical_time_constant_s},
            {"onset_rad", validator.rotated_rad},
            {"gravity", "on: the table away, the weight brought onto the grasp over hold_load_ramp_s"}}},
          {"tau_max_Nm", tau},
          {"summary", ProbeSummaryToJson(all)},
          {"by_object", by_object},
          {"probes", lines}};
}

ObjectModel ProbeBox(double width_m, double friction) {
  if (!(width_m > 0)) ThrowInput("probe box", "width", "must be > 0 m, got " + FormatNumber(width_m));
  ObjectModel o;
  std::ostringstream name;
  name.imbue(std::locale::classic());
  name << "box_w" << std::llround(width_m * 1000) << "mm";
  o.name = name.str();
  o.source = "probe:" + o.name;
  o.friction = friction;
  Part p;
  p.name = "body";
  p.shape = Shape::kBox;
  p.size_m = Eigen::Vector3d(0.02, 0.5 * width_m, 0.03);
  p.mass_kg = 0.2;
  o.parts.push_back(p);
  ComputeMassProperties(o, 0.2);
  o.X_WO = DefaultRestingPose(o);
  return o;
}

Grasp ProbeBoxGrasp(double width_m) {
  Grasp g;
  g.id = "top_centre";
  // O at the box's centre, 0.03 m above the table; G 0.004 m higher, x_G down, y_G = y_O.
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, -1);
  R.col(1) = Eigen::Vector3d(0, 1, 0);
  R.col(2) = R.col(0).cross(R.col(1));
  g.X_OG = Pose::Identity();
  g.X_OG.linear() = R;
  g.X_OG.translation() = Eigen::Vector3d(0, 0, 0.004);
  g.width_m = width_m;
  return g;
}

}  // namespace graspscore

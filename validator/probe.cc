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

namespace graspscore {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

int Steps(double seconds, double dt) {
  return std::max(0, static_cast<int>(std::llround(seconds / dt)));
}

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// One ramp from the grasped state in d (already restored).
RampResult Ramp(const Scene& scene, mjData* d, const ProbeParams& p, int axis, int sign,
                double table_away_m) {
  const mjModel* m = scene.model.get();
  const SceneIds& ids = scene.ids;
  const double dt = m->opt.timestep;
  RampResult r;
  r.axis = axis;
  r.sign = sign;
  r.tau_at_angle_Nm.assign(p.report_angles_rad.size(), std::nullopt);
  double* xfrc = d->xfrc_applied + 6 * ids.object_body;
  const auto fail = [&](const std::string& why) {
    r.trigger = "sim_error";
    r.reason = why;
    return r;
  };

  try {
    // Gravity off for the object (its weight cancelled at its CoM), table away.
    d->mocap_pos[3 * ids.table_mocap + 2] -= table_away_m;
    for (int k = 0; k < 3; ++k) xfrc[k] = -m->body_mass[ids.object_body] * m->opt.gravity[k];
    for (int k = 3; k < 6; ++k) xfrc[k] = 0;
    for (int i = 0, n = Steps(p.relax_time_s, dt); i < n; ++i) {
      mj_step(m, d);
      ++r.steps;
    }
    if (DataWarningCount(d) > 0) return fail("MuJoCo warning while relaxing: " + DataWarningText(d));
    const Pose X_GO_ref = BodyPose(d, ids.gripper_body).inverse() * BodyPose(d, ids.object_body);
    if (!X_GO_ref.matrix().allFinite()) return fail("state is not finite after relaxing");
    const Eigen::Matrix3d R_GO_ref = X_GO_ref.linear();
    const Eigen::Vector3d p_O_grasp = X_GO_ref.inverse().translation();

    // Go on past the onset until ΔR has crossed every report angle.
    double last_angle = p.onset_rad;
    for (double a : p.report_angles_rad) last_angle = std::max(last_angle, a);
    const int window = std::max(1, Steps(p.speed_window_s, dt));
    std::vector<Eigen::Matrix3d> recent(static_cast<size_t>(window), R_GO_ref);  // ring buffer
    const double T = p.ramp_time_constant_s;
    const int n_max = static_cast<int>(std::ceil(T * std::log(p.max_torque_Nm / p.ramp_start_Nm) / dt));
    const auto torque_at = [&](int i) {
      return std::min(p.max_torque_Nm, p.ramp_start_Nm * std::exp(i * dt / T));
    };
    bool onset = false;
    for (int i = 1; i <= n_max; ++i) {
      const double tau = torque_at(i);
      const mjtNum* R_WG = d->xmat + 9 * ids.gripper_body;  // axis i of G in W: column i
      for (int k = 0; k < 3; ++k) xfrc[3 + k] = sign * tau * R_WG[3 * k + axis];
      mj_step(m, d);
      ++r.steps;
      if (DataWarningCount(d) > 0) return fail("MuJoCo warning: " + DataWarningText(d));
      const Pose X_GO = BodyPose(d, ids.gripper_body).inverse() * BodyPose(d, ids.object_body);
      if (!X_GO.matrix().allFinite()) return fail("state is not finite");
      const double angle = RotationAngle(R_GO_ref, X_GO.linear());
      for (size_t k = 0; k < p.report_angles_rad.size(); ++k)
        if (!r.tau_at_angle_Nm[k] && angle > p.report_angles_rad[k]) r.tau_at_angle_Nm[k] = tau;
      Eigen::Matrix3d& oldest = recent[static_cast<size_t>(i % window)];
      const double speed = i >= window ? RotationAngle(oldest, X_GO.linear()) / (window * dt) : 0.0;
      oldest = X_GO.linear();
      if (!onset && (angle > p.onset_rad || speed > p.onset_speed_radps)) {
        onset = true;
        r.turned = true;
        r.trigger = angle > p.onset_rad ? "angle" : "speed";
        const int at = r.trigger == "angle" ? i : std::max(0, i - window);
        r.onset_Nm = torque_at(at);
        r.onset_s = at * dt;
        r.rate_Nm_per_s = r.onset_Nm / T;
        r.rotation_rad = angle;
        r.slip_m = (X_GO * p_O_grasp).norm();
      }
      if (onset && angle > last_angle) break;
    }
    if (!onset) {
      r.trigger = "cap";
      r.onset_Nm = p.max_torque_Nm;
      r.onset_s = n_max * dt;
      r.rate_Nm_per_s = p.max_torque_Nm / T;
      const Pose X_GO = BodyPose(d, ids.gripper_body).inverse() * BodyPose(d, ids.object_body);
      r.rotation_rad = RotationAngle(R_GO_ref, X_GO.linear());
      r.slip_m = (X_GO * p_O_grasp).norm();
    }
  } catch (const MujocoError& e) {
    d->pstack = 0;
    return fail(e.what());
  }
  return r;
}

// Index of a ramp in a GraspProbe's canonical order: 2·axis + (sign < 0).
std::vector<std::pair<int, int>> RampsOf(const ProbeParams& p) {
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < 3; ++a) {
    if (!p.axes[static_cast<size_t>(a)]) continue;
    out.emplace_back(a, 1);
    if (p.both_signs) out.emplace_back(a, -1);
  }
  return out;
}

nlohmann::json OptionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

const nlohmann::json& Field(const nlohmann::json& j, const char* key, const std::string& where) {
  return Require(j, key, where, "");
}

double NumberField(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = Field(j, key, where);
  if (!v.is_number()) ThrowInput(where, key, "expected a number, got " + v.dump());
  return v.get<double>();
}

std::string StringField(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = Field(j, key, where);
  if (!v.is_string()) ThrowInput(where, key, "expected a string, got " + v.dump());
  return v.get<std::string>();
}

bool BoolField(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = Field(j, key, where);
  if (!v.is_boolean()) ThrowInput(where, key, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

}  // namespace

void CheckProbeParams(const ProbeParams& p, const std::string& where) {
  const auto positive = [&](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) ThrowInput(where, field, "must be > 0, got " + FormatNumber(v));
  };
  positive(p.ramp_start_Nm, "ramp_start_Nm");
  positive(p.ramp_time_constant_s, "ramp_time_constant_s");
  positive(p.max_torque_Nm, "max_torque_Nm");
  if (!(p.max_torque_Nm > p.ramp_start_Nm))
    ThrowInput(where, "max_torque_Nm", "must exceed ramp_start_Nm (" + FormatNumber(p.ramp_start_Nm) +
                                           " N·m), got " + FormatNumber(p.max_torque_Nm));
  positive(p.onset_rad, "onset_rad");
  positive(p.onset_speed_radps, "onset_speed_radps");
  positive(p.speed_window_s, "speed_window_s");
  if (!(p.relax_time_s >= 0)) ThrowInput(where, "relax_time_s", "must be ≥ 0, got " + FormatNumber(p.relax_time_s));
  for (size_t k = 0; k < p.report_angles_rad.size(); ++k)
    if (!(p.report_angles_rad[k] > 0 && p.report_angles_rad[k] < 3.14159))
      ThrowInput(where, "report_angles_rad[" + std::to_string(k) + "]",
                 "must be in (0, π), got " + FormatNumber(p.report_angles_rad[k]));
  if (!p.axes[0] && !p.axes[1] && !p.axes[2]) ThrowInput(where, "axes", "names no axis");
  const double ramp_s = p.ramp_time_constant_s * std::log(p.max_torque_Nm / p.ramp_start_Nm);
  if (ramp_s > 600)
    ThrowInput(where, "ramp_time_constant_s",
               "a ramp would take " + FormatNumber(ramp_s) + " s of simulated time (more than 600 s)");
}

ProbeParams ProbeParamsFromJson(const nlohmann::json& j, const std::string& where) {
  ProbeParams p;
  if (!j.is_object()) ThrowInput(where, "", "expected a JSON object, got " + j.dump());
  static const std::set<std::string> keys = {
      "ramp_start_Nm", "ramp_time_constant_s", "max_torque_Nm", "relax_time_s", "onset_rad",
      "onset_speed_radps",  "speed_window_s",    "report_angles_rad", "axes", "both_signs"};
  for (const auto& [k, v] : j.items())
    if (!keys.count(k)) ThrowInput(where, k, "unknown probe parameter");
  p.ramp_start_Nm = Number(j, "ramp_start_Nm", where, p.ramp_start_Nm);
  p.ramp_time_constant_s = Number(j, "ramp_time_constant_s", where, p.ramp_time_constant_s);
  p.max_torque_Nm = Number(j, "max_torque_Nm", where, p.max_torque_Nm);
  p.relax_time_s = Number(j, "relax_time_s", where, p.relax_time_s);
  p.onset_rad = Number(j, "onset_rad", where, p.onset_rad);
  p.onset_speed_radps = Number(j, "onset_speed_radps", where, p.onset_speed_radps);
  p.speed_window_s = Number(j, "speed_window_s", where, p.speed_window_s);
  if (j.contains("report_angles_rad")) {
    const nlohmann::json& a = j["report_angles_rad"];
    if (!a.is_array()) ThrowInput(where, "report_angles_rad", "expected an array of numbers");
    p.report_angles_rad.clear();
    for (size_t k = 0; k < a.size(); ++k) {
      if (!a[k].is_number())
        ThrowInput(where, "report_angles_rad[" + std::to_string(k) + "]", "expected a number, got " + a[k].dump());
      p.report_angles_rad.push_back(a[k].get<double>());
    }
  }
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
  if (j.contains("both_signs")) p.both_signs = BoolField(j, "both_signs", where);
  CheckProbeParams(p, where);
  return p;
}

nlohmann::json ProbeParamsToJson(const ProbeParams& p) {
  nlohmann::json axes = nlohmann::json::array();
  for (int a = 0; a < 3; ++a)
    if (p.axes[static_cast<size_t>(a)]) axes.push_back(kAxisNames[a]);
  return {{"ramp_start_Nm", p.ramp_start_Nm},
          {"ramp_time_constant_s", p.ramp_time_constant_s},
          {"max_torque_Nm", p.max_torque_Nm},
          {"relax_time_s", p.relax_time_s},
          {"onset_rad", p.onset_rad},
          {"onset_speed_radps", p.onset_speed_radps},
          {"speed_window_s", p.speed_window_s},
          {"report_angles_rad", p.report_angles_rad},
          {"axes", axes},
          {"both_signs", p.both_signs}};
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
  if (!prepared.feasible) {
    out.wall_ms = Millis(start);
    return out;
  }
  const mjModel* m = scene.model.get();
  mjData* d = runner.data();
  // Every ramp starts from the grasped state.
  DataPtr snapshot = MakeData(m);
  mj_copyData(snapshot.get(), m, d);
  const double table_away_m = ValidatorParams{}.table_away_m;
  for (const auto& [axis, sign] : RampsOf(params)) {
    mj_copyData(d, m, snapshot.get());
    out.ramps.push_back(Ramp(scene, d, params, axis, sign, table_away_m));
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
  std::vector<size_t> todo;
  for (size_t i = 0; i < grasps.size(); ++i)
    if (!skipped.count(grasps[i].id)) todo.push_back(i);
  const size_t n = todo.size();
  std::vector<GraspProbe> results(n);
  std::vector<char> ready(n, 0);
  std::mutex mutex;
  std::condition_variable cv;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  const auto work = [&] {
    try {
      RolloutRunner runner(scene, validator);
      for (size_t i = next++; i < n && !stop; i = next++) {
        GraspProbe r = ProbeGrasp(runner, scene, grasps[todo[i]], params, seed);
        std::lock_guard<std::mutex> lock(mutex);
        results[i] = std::move(r);
        ready[i] = 1;
        cv.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(n, 1))));
  for (int k = 0; k < t; ++k) pool.emplace_back(work);
  std::exception_ptr sink_error;
  for (size_t i = 0; i < n; ++i) {
    GraspProbe r;
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return ready[i] || stop.load(); });
      if (!ready[i]) break;
      r = std::move(results[i]);
    }
    try {
      sink(r);
    } catch (...) {
      sink_error = std::current_exception();
      stop = true;
      break;
    }
  }
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  if (sink_error) std::rethrow_exception(sink_error);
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
      if (r.trigger == "sim_error") continue;
      values[static_cast<size_t>(r.axis)].push_back(r.onset_Nm);
      out[static_cast<size_t>(r.axis)].censored += r.turned ? 0 : 1;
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
  for (const RampResult& r : p.ramps) {
    nlohmann::json at = nlohmann::json::array();
    for (const auto& v : r.tau_at_angle_Nm) at.push_back(OptionalNumber(v));
    ramps.push_back({{"axis", kAxisNames[r.axis]},
                     {"sign", r.sign},
                     {"turned", r.turned},
                     {"trigger", r.trigger},
                     {"reason", r.reason},
                     {"onset_Nm", r.onset_Nm},
                     {"onset_s", r.onset_s},
                     {"rate_Nm_per_s", r.rate_Nm_per_s},
                     {"rotation_rad", r.rotation_rad},
                     {"slip_m", r.slip_m},
                     {"tau_at_angle_Nm", at},
                     {"steps", r.steps}});
  }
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
  p.object = StringField(j, "object", where);
  p.grasp_id = StringField(j, "grasp_id", where);
  p.feasible = BoolField(j, "feasible", where);
  const std::string outcome = StringField(j, "outcome", where);
  const auto o = ParseOutcome(outcome);
  if (!o) ThrowInput(where, "outcome", "unknown outcome \"" + outcome + "\"");
  p.outcome = *o;
  p.reason = StringField(j, "reason", where);
  p.opening_m = NumberField(j, "opening_m", where);
  p.wall_ms = NumberField(j, "wall_ms", where);
  const nlohmann::json& ramps = Field(j, "ramps", where);
  if (!ramps.is_array()) ThrowInput(where, "ramps", "expected an array");
  for (size_t k = 0; k < ramps.size(); ++k) {
    const nlohmann::json& rj = ramps[k];
    const std::string w = where + ": ramps[" + std::to_string(k) + "]";
    RampResult r;
    const std::string axis = StringField(rj, "axis", w);
    const auto it = std::find(std::begin(kAxisNames), std::end(kAxisNames), axis);
    if (it == std::end(kAxisNames)) ThrowInput(w, "axis", "expected \"x\", \"y\" or \"z\", got \"" + axis + "\"");
    r.axis = static_cast<int>(it - std::begin(kAxisNames));
    r.sign = NumberField(rj, "sign", w) < 0 ? -1 : 1;
    r.turned = BoolField(rj, "turned", w);
    r.trigger = StringField(rj, "trigger", w);
    r.reason = StringField(rj, "reason", w);
    r.onset_Nm = NumberField(rj, "onset_Nm", w);
    r.onset_s = NumberField(rj, "onset_s", w);
    r.rate_Nm_per_s = NumberField(rj, "rate_Nm_per_s", w);
    r.rotation_rad = NumberField(rj, "rotation_rad", w);
    r.slip_m = NumberField(rj, "slip_m", w);
    r.steps = static_cast<int>(NumberField(rj, "steps", w));
    const nlohmann::json& at = Field(rj, "tau_at_angle_Nm", w);
    if (!at.is_array()) ThrowInput(w, "tau_at_angle_Nm", "expected an array");
    for (const nlohmann::json& v : at)
      r.tau_at_angle_Nm.push_back(v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt);
    p.ramps.push_back(std::move(r));
  }
  return p;
}

std::vector<GraspProbe> ReadProbeLines(const std::string& path) {
  std::vector<GraspProbe> out;
  if (!std::filesystem::exists(path)) return out;
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowInput(path, "", "cannot open file");
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (complete < text.size()) {
    std::filesystem::resize_file(path, complete);
    text.resize(complete);
  }
  std::istringstream lines(text);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": line " + std::to_string(n);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      ThrowInput(where, "", std::string("malformed JSON: ") + e.what());
    }
    out.push_back(GraspProbeFromJson(j, where));
  }
  return out;
}

nlohmann::json ProbeSummaryToJson(const std::array<AxisSummary, 3>& summary) {
  nlohmann::json j = nlohmann::json::object();
  const auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (size_t a = 0; a < 3; ++a) {
    const AxisSummary& s = summary[a];
    j[kAxisNames[a]] = {{"n", s.n},           {"censored", s.censored}, {"median_Nm", num(s.median_Nm)},
                        {"min_Nm", num(s.min_Nm)}, {"max_Nm", num(s.max_Nm)}, {"q1_Nm", num(s.q1_Nm)},
                        {"q3_Nm", num(s.q3_Nm)}};
  }
  return j;
}

nlohmann::json ProbeReportToJson(const std::vector<GraspProbe>& probes, const GripperSpec& gripper,
                                 const SceneOptions& scene, const ProbeParams& params) {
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
  for (int a = 0; a < 3; ++a) tau.push_back(std::isfinite(medians[a]) ? nlohmann::json(medians[a]) : nlohmann::json(nullptr));
  return {{"schema", "graspscore.probe_report/1"},
          {"gripper", {{"name", gripper.name}, {"grip_force_N", gripper.grip_force_N}}},
          {"scene", SceneOptionsToJson(scene)},
          {"params", ProbeParamsToJson(params)},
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

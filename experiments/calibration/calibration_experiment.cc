#include "experiments/calibration/calibration_experiment.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "analyzer/agreement.h"
#include "analyzer/analysis.h"
#include "analyzer/error.h"
#include "analyzer/geometry.h"
#include "analyzer/json_util.h"
#include "analyzer/object_io.h"
#include "analyzer/proposer.h"
#include "validator/batch.h"
#include "validator/rollout.h"

namespace graspscore {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
constexpr double kTauTolerance = 0.25;       // target: calibrated within 25 % of the probe
constexpr double kBalancedAccuracyTarget = 0.90;
constexpr double kPrecisionTarget = 0.95;

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

nlohmann::json Ratio(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string Fixed(double v, int digits = 2) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// What on disk depends on: a rerun into the same folder must use the same.
nlohmann::json Settings(const CalibrationExperimentOptions& o, const GripperSpec& gripper,
                        const std::vector<std::string>& objects) {
  return {{"objects", objects},
          {"count", o.count},
          {"seed", o.seed},
          {"slide_directions", o.slide_directions},
          {"gripper",
           {{"name", gripper.name},
            {"grip_force_N", gripper.grip_force_N},
            {"max_opening_m", gripper.max_opening_m}}},
          {"scene", SceneOptionsToJson(o.scene)},
          {"validator", ValidatorParamsToJson(o.validator)},
          {"probe", ProbeParamsToJson(o.probe)}};
}

// Writes DIR/experiment.json, or checks that the one there has the same settings.
void CheckOrWriteSettings(const fs::path& dir, const nlohmann::json& settings) {
  const fs::path path = dir / "experiment.json";
  if (fs::exists(path)) {
    const nlohmann::json old = ReadJsonFile(path.string());
    const nlohmann::json& was = Require(old, "settings", path.string(), "");
    for (const auto& [key, value] : settings.items())
      if (!was.contains(key) || was[key] != value)
        ThrowInput(path.string(), "settings." + key,
                   "this folder holds a run with other settings (" +
                       (was.contains(key) ? was[key].dump() : std::string("missing")) + ", now " +
                       value.dump() + "): use another --out, or delete the folder to start over");
    return;
  }
  WriteJsonFile(path.string(), {{"schema", "graspscore.experiment.settings/1"}, {"settings", settings}});
}

// Everything the experiment keeps of one object.
struct ObjectRun {
  std::string name;
  Analysis analysis;
  Pairing pairing;
  std::vector<GraspProbe> probes;                     // in grasp order
  std::map<std::string, Outcome> outcomes;            // RecordKey → outcome
  std::vector<Eigen::Vector3d> support_W;             // surface points on the table [m]
  int grasps = 0;
};

constexpr int kSupportSamples = 6000;       // surface points drawn to find the support
constexpr double kSupportHeight_m = 0.001;  // points this close to the table support it

// Points of the object's surface, at rest at X_WO, that touch the table (in W).
std::vector<Eigen::Vector3d> SupportPoints(const ObjectModel& object, const Pose& X_WO, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> all;
  double z_min = std::numeric_limits<double>::infinity();
  for (const SurfacePoint& s : SampleSurface(object, kSupportSamples, rng)) {
    all.push_back(X_WO * s.p_O);
    z_min = std::min(z_min, all.back().z());
  }
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : all)
    if (p.z() < z_min + kSupportHeight_m) out.push_back(p);
  return out;
}

// The wedge condition of a slide along u (unit, horizontal) of a grasp centred at p_WG.
bool Wedges(const std::vector<Eigen::Vector3d>& support_W, const Eigen::Vector3d& p_WG,
            const Eigen::Vector3d& u, double table_friction) {
  if (support_W.empty()) return false;
  double reach = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : support_W) reach = std::max(reach, (p - p_WG).dot(u));
  const double h = p_WG.z() - support_W.front().z();
  return table_friction * h > reach;
}

// Per-grasp probed onset per axis and sign: [axis][sign < 0].
using GraspLimits = std::array<std::array<double, 2>, 3>;

std::map<std::string, GraspLimits> ProbeLimitsByGrasp(const std::vector<GraspProbe>& probes) {
  std::map<std::string, GraspLimits> out;
  for (const GraspProbe& p : probes) {
    if (!p.feasible) continue;
    GraspLimits l;
    for (auto& a : l) a = {std::nan(""), std::nan("")};
    for (const RampResult& r : p.ramps)
      if (r.trigger != "sim_error") l[static_cast<size_t>(r.axis)][r.sign < 0 ? 1 : 0] = r.onset_Nm;
    out[p.grasp_id] = l;
  }
  return out;
}

// Stable iff |τ_i| ≤ the grasp's own probed onset for the sign of τ_i on every axis;
// nullopt when the grasp has no probe.
std::optional<bool> PredictWithGraspProbe(const LabelledExample& e,
                                          const std::map<std::string, std::map<std::string, GraspLimits>>& by_object) {
  const auto o = by_object.find(e.object);
  if (o == by_object.end()) return std::nullopt;
  const auto g = o->second.find(e.grasp_id);
  if (g == o->second.end()) return std::nullopt;
  for (size_t a = 0; a < 3; ++a) {
    const double limit = g->second[a][e.tau_G[static_cast<Eigen::Index>(a)] < 0 ? 1 : 0];
    if (!std::isfinite(limit)) return std::nullopt;
    if (std::abs(e.tau_G[static_cast<Eigen::Index>(a)]) > limit) return false;
  }
  return true;
}

// Held-out errors of one test, by what the rollout did.
struct ErrorBreakdown {
  int fp = 0, fp_slipped = 0, fp_dropped = 0, fp_rotated = 0, fn = 0, n = 0;
};

}  // namespace

nlohmann::json RunCalibrationExperiment(const CalibrationExperimentOptions& o) {
  const auto start = Clock::now();
  if (o.out_dir.empty()) ThrowInput("--out", "", "an output folder is required");
  if (o.count < 1) ThrowInput("--count", "", "must be ≥ 1, got " + std::to_string(o.count));
  CheckProbeParams(o.probe, "probe parameters");
  CheckValidatorParams(o.validator, "validator parameters");
  const GripperSpec gripper = o.gripper ? *o.gripper : DefaultGripperSpec();
  const std::vector<std::string> names = o.objects.empty() ? BuiltinObjectNames() : o.objects;
  const fs::path dir(o.out_dir);
  fs::create_directories(dir / "objects");
  CheckOrWriteSettings(dir, Settings(o, gripper, names));
  const auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };

  const std::vector<TestSpec> tests = MakeTests(true, true, true, o.slide_directions);
  std::vector<ObjectRun> runs;
  std::vector<LabelledExample> examples;
  int total_rollouts = 0, total_probes = 0;
  std::int64_t rollouts_now = 0, probes_now = 0;  // run by this invocation (the rest: on disk)
  for (size_t k = 0; k < names.size(); ++k) {
    const auto t0 = Clock::now();
    const std::string prefix = "[" + std::to_string(k + 1) + "/" + std::to_string(names.size()) + "] ";
    ObjectModel object = LoadObject(names[k], std::nullopt);
    const fs::path odir = dir / "objects" / object.name;
    fs::create_directories(odir);
    say(prefix + object.name + ": building the scene and proposing " + std::to_string(o.count) + " grasps");
    const Scene scene = BuildScene(object, gripper, o.scene);
    // Propose and analyse at the pose the simulated object came to rest in.
    object.X_WO = scene.X_WO_settled;
    ProposerParams pp;
    pp.count = o.count;
    pp.seed = o.seed;
    const std::vector<Grasp> grasps = ProposalGrasps(ProposeGrasps(object, gripper, pp));
    WriteGrasps((odir / "grasps.json").string(), grasps, object.name);
    AnalysisOptions ao;
    ao.table_friction = o.scene.table_friction;
    ao.slide_directions = o.slide_directions;
    ObjectRun run;
    run.name = object.name;
    run.grasps = static_cast<int>(grasps.size());
    run.support_W = SupportPoints(object, object.X_WO, o.seed);
    run.analysis = AnalyzeGrasps(object, gripper, grasps, ao);
    const std::string analysis_path = (odir / "analysis.json").string();
    WriteJsonFile(analysis_path, AnalysisToJson(run.analysis));

    // Rollouts, appended as they finish.
    const std::string rollouts_path = (odir / "rollouts.jsonl").string();
    BatchOptions bo;
    bo.threads = o.threads;
    bo.seed = o.seed;
    bo.tests = tests;
    bo.skip = ReadDoneKeys(rollouts_path);
    bo.progress = [&](const BatchProgress& p) {
      say(prefix + object.name + ": rollouts " + std::to_string(p.rollouts_done) + "/" +
          std::to_string(p.rollouts_total) + ", " + Fixed(p.elapsed_s, 0) + " s");
    };
    {
      RolloutWriter writer(rollouts_path, true);
      const RecordContext context{object.name, PadModelName(o.scene.pad.model), o.seed};
      rollouts_now += RunBatch(scene, o.validator, grasps, bo, [&](const RolloutResult& r) {
                        writer.Write(RolloutToJson(r, context));
                      }).rollouts;
    }

    // Probes, appended as they finish.
    const std::string probe_path = (odir / "probe.jsonl").string();
    std::map<std::string, GraspProbe> probed;
    for (GraspProbe& p : ReadProbeLines(probe_path)) probed[p.grasp_id] = std::move(p);
    std::vector<std::string> skip;
    for (const auto& [id, p] : probed) skip.push_back(id);
    {
      RolloutWriter writer(probe_path, true);
      int done = 0;
      ProbeGrasps(scene, o.validator, o.probe, grasps, o.threads, o.seed, skip, [&](const GraspProbe& p) {
        writer.Write(GraspProbeToJson(p));
        probed[p.grasp_id] = p;
        ++probes_now;
        say(prefix + object.name + ": probed " + std::to_string(++done) + "/" +
            std::to_string(grasps.size() - skip.size()) + " grasps");
      });
    }
    for (const Grasp& g : grasps)
      if (probed.count(g.id)) run.probes.push_back(probed[g.id]);

    // Labels.
    const std::vector<RolloutRecord> records = ReadRollouts(rollouts_path);
    for (const RolloutRecord& r : records)
      run.outcomes[RecordKey(r.grasp_id, r.test,
                             r.test == TestKind::kSlide ? std::optional<double>(r.direction_deg) : std::nullopt)] =
          r.outcome;
    run.pairing = PairRollouts(run.analysis, analysis_path, records, rollouts_path, PairingOptions{});
    examples.insert(examples.end(), run.pairing.examples.begin(), run.pairing.examples.end());
    total_rollouts += static_cast<int>(records.size());
    total_probes += static_cast<int>(run.probes.size());
    if (o.log) {
      std::ostringstream line;
      line << prefix << object.name << ": " << grasps.size() << " grasps, " << records.size()
           << " rollouts (" << run.pairing.examples.size() << " labelled, " << run.pairing.excluded
           << " infeasible or sim_error), " << run.probes.size() << " probed, " << Fixed(Seconds(t0), 0)
           << " s";
      o.log(line.str());
    }
    runs.push_back(std::move(run));
  }
  if (examples.empty())
    ThrowInput(o.out_dir, "", "no labelled examples: every rollout was infeasible or a sim_error");

  // Probe: pooled over objects, grasps and signs.
  std::vector<GraspProbe> all_probes;
  for (const ObjectRun& r : runs) all_probes.insert(all_probes.end(), r.probes.begin(), r.probes.end());
  const std::array<AxisSummary, 3> probe_summary = SummarizeProbes(all_probes);
  const Eigen::Vector3d tau_probe = SummaryMedians(probe_summary);

  // Calibration on folds of objects.
  const Limits prior = o.prior ? *o.prior : Limits{kThesisOrderTauMax_Nm, gripper.ranking.margin_threshold};
  const std::string prior_source =
      !o.prior_source.empty() ? o.prior_source
                              : "thesis-order provisional limits (hand-set, independent of the probe)";
  CalibrationParams cp;
  cp.folds = o.folds;
  cp.recall_floor = o.recall_floor;
  const Calibration c = Calibrate(examples, prior, cp);
  const CrossValidation& cv = c.cross_validation;
  std::ostringstream source;
  source << "graspscore experiment calibration: " << examples.size() << " labelled examples on "
         << c.n_objects << " objects, " << cv.folds << "-fold validation by object; prior ["
         << FormatNumber(prior.tau_max_Nm.x()) << ", " << FormatNumber(prior.tau_max_Nm.y()) << ", "
         << FormatNumber(prior.tau_max_Nm.z()) << "] N·m from " << prior_source;
  WriteJsonFile((dir / "limits.json").string(), LimitsToJson(c, source.str()));
  // The same fit on the lift and hold tests alone (the gravity load only).
  std::vector<LabelledExample> lifts;
  for (const LabelledExample& e : examples)
    if (e.test != TestKind::kSlide) lifts.push_back(e);
  std::optional<Calibration> c_lift;
  if (!lifts.empty()) c_lift = Calibrate(lifts, prior, cp);

  // Held-out predictions of every example (the fold's fit), for the error breakdown.
  std::map<std::string, const FitResult*> fit_of_object;
  for (const FoldResult& f : cv.per_fold)
    for (const std::string& obj : f.held_out_objects) fit_of_object[obj] = &f.fit;
  std::map<std::string, const ObjectRun*> run_of;
  for (const ObjectRun& r : runs) run_of[r.name] = &r;
  std::map<std::string, std::map<std::string, GraspLimits>> grasp_limits;
  for (const ObjectRun& r : runs) grasp_limits[r.name] = ProbeLimitsByGrasp(r.probes);
  std::array<ErrorBreakdown, kNumTestKinds> breakdown{};
  AgreementReport probe_constant, probe_per_grasp, wedge_only, wedge_and_probe;
  int wedges = 0, wedges_failed = 0, slides_failed = 0;
  int without_probe = 0;
  for (const LabelledExample& e : examples) {
    probe_constant.Add(PredictStable(e.tau_G, tau_probe), e);
    if (const auto p = PredictWithGraspProbe(e, grasp_limits))
      probe_per_grasp.Add(*p, e);
    else
      ++without_probe;
    if (e.test == TestKind::kSlide) {
      // Wedge condition at this slide's direction, from the analysis' own pose.
      const ObjectRun& run = *run_of[e.object];
      const Grasp* grasp = nullptr;
      for (const GraspAnalysis& g : run.analysis.grasps)
        if (g.grasp.id == e.grasp_id) grasp = &g.grasp;
      if (grasp != nullptr) {
        const Eigen::Vector3d p_WG = (run.analysis.X_WO * grasp->X_OG).translation();
        const double th = e.direction_deg * 3.14159265358979323846 / 180;
        const bool wedge = Wedges(run.support_W, p_WG, Eigen::Vector3d(std::cos(th), std::sin(th), 0),
                                  run.analysis.options.table_friction);
        wedges += wedge;
        wedges_failed += wedge && !e.stable;
        slides_failed += !e.stable;
        wedge_only.Add(!wedge, e);
        if (const auto p = PredictWithGraspProbe(e, grasp_limits)) wedge_and_probe.Add(!wedge && *p, e);
      }
    }
    const auto f = fit_of_object.find(e.object);
    if (f == fit_of_object.end()) continue;
    ErrorBreakdown& b = breakdown[static_cast<size_t>(e.test)];
    ++b.n;
    const bool predicted = PredictStable(e.tau_G, f->second->limits.tau_max_Nm);
    if (predicted && !e.stable) {
      ++b.fp;
      const auto& outcomes = run_of[e.object]->outcomes;
      const auto it = outcomes.find(RecordKey(
          e.grasp_id, e.test, e.test == TestKind::kSlide ? std::optional<double>(e.direction_deg) : std::nullopt));
      const Outcome out = it == outcomes.end() ? Outcome::kRotated : it->second;
      b.fp_slipped += out == Outcome::kSlipped;
      b.fp_dropped += out == Outcome::kDropped;
      b.fp_rotated += out == Outcome::kRotated;
    }
    if (!predicted && e.stable) ++b.fn;
  }

  // The document.
  const nlohmann::json fitted = CalibrationToJson(c);
  nlohmann::json axes = nlohmann::json::array();
  nlohmann::json tau_cal = nlohmann::json::array(), tau_pr = nlohmann::json::array();
  for (size_t a = 0; a < 3; ++a) {
    const double cal = c.fit.limits.tau_max_Nm[static_cast<Eigen::Index>(a)];
    const double pr = tau_probe[static_cast<Eigen::Index>(a)];
    tau_cal.push_back(cal);
    tau_pr.push_back(Ratio(pr));
    const AxisFit& f = c.fit.axes[a];
    nlohmann::json folds = nlohmann::json::array();
    for (const FoldResult& fr : cv.per_fold) folds.push_back(fr.fit.limits.tau_max_Nm[static_cast<Eigen::Index>(a)]);
    const double rel = cal / pr - 1;
    const bool identified = !f.kept_prior && f.upper_Nm.has_value();
    axes.push_back({{"axis", kAxisNames[a]},
                    {"prior_Nm", prior.tau_max_Nm[static_cast<Eigen::Index>(a)]},
                    {"probe_Nm", Ratio(pr)},
                    {"probe_q1_Nm", Ratio(probe_summary[a].q1_Nm)},
                    {"probe_q3_Nm", Ratio(probe_summary[a].q3_Nm)},
                    {"probe_min_Nm", Ratio(probe_summary[a].min_Nm)},
                    {"probe_max_Nm", Ratio(probe_summary[a].max_Nm)},
                    {"probe_ramps", probe_summary[a].n},
                    {"probe_censored", probe_summary[a].censored},
                    {"calibrated_Nm", cal},
                    {"per_fold_Nm", folds},
                    {"bracket_lower_Nm", f.lower_Nm},
                    {"bracket_upper_Nm", f.upper_Nm ? nlohmann::json(*f.upper_Nm) : nlohmann::json(nullptr)},
                    {"kept_prior", f.kept_prior},
                    {"identified", identified},
                    {"relative_to_probe", Ratio(rel)},
                    {"within_25_percent", std::isfinite(rel) && std::abs(rel) <= kTauTolerance}});
  }
  nlohmann::json per_test = nlohmann::json::object();
  for (TestKind t : {TestKind::kLift, TestKind::kHold, TestKind::kSlide}) {
    const size_t i = static_cast<size_t>(t);
    const ErrorBreakdown& b = breakdown[i];
    per_test[TestKindName(t)] = {
        {"n_examples", c.n_examples[i]},
        {"balanced_accuracy_before", Ratio(BalancedAccuracy(cv.before.by_test[i]))},
        {"balanced_accuracy_after", Ratio(BalancedAccuracy(cv.after.by_test[i]))},
        {"precision_stable_before", Ratio(PrecisionStable(cv.before.by_test[i]))},
        {"precision_stable_after", Ratio(PrecisionStable(cv.after.by_test[i]))},
        {"precision_recommended_before", Ratio(PrecisionStable(cv.before_recommended.by_test[i]))},
        {"precision_recommended", Ratio(PrecisionStable(cv.after_recommended.by_test[i]))},
        {"recommended_after", ConfusionToJson(cv.after_recommended.by_test[i])},
        {"confusion_before", ConfusionToJson(cv.before.by_test[i])},
        {"confusion_after", ConfusionToJson(cv.after.by_test[i])},
        {"balanced_accuracy_probe_constant", Ratio(BalancedAccuracy(probe_constant.by_test[i]))},
        {"balanced_accuracy_probe_per_grasp", Ratio(BalancedAccuracy(probe_per_grasp.by_test[i]))},
        {"balanced_accuracy_after_lift_only_fit",
         c_lift && t != TestKind::kSlide ? Ratio(BalancedAccuracy(c_lift->cross_validation.after.by_test[i]))
                                         : nlohmann::json(nullptr)},
        {"precision_recommended_lift_only_fit",
         c_lift && t != TestKind::kSlide
             ? Ratio(PrecisionStable(c_lift->cross_validation.after_recommended.by_test[i]))
             : nlohmann::json(nullptr)},
        {"held_out_errors",
         {{"false_stable", b.fp},
          {"false_stable_slipped", b.fp_slipped},
          {"false_stable_dropped", b.fp_dropped},
          {"false_stable_rotated", b.fp_rotated},
          {"false_unstable", b.fn}}}};
  }
  nlohmann::json outcomes = nlohmann::json::object();
  OutcomeCounts counts{};
  for (const ObjectRun& r : runs)
    for (size_t t = 0; t < counts.size(); ++t)
      for (size_t k = 0; k < counts[t].size(); ++k) counts[t][k] += r.pairing.outcomes[t][k];
  nlohmann::json by_object = nlohmann::json::object();
  for (const ObjectRun& r : runs) {
    by_object[r.name] = {{"grasps", r.grasps},
                         {"labelled", r.pairing.examples.size()},
                         {"excluded", r.pairing.excluded},
                         {"outcomes", OutcomeCountsToJson(r.pairing.outcomes)},
                         {"probe", ProbeSummaryToJson(SummarizeProbes(r.probes))},
                         {"held_out_after", ConfusionToJson(cv.after.by_object.count(r.name)
                                                                ? cv.after.by_object.at(r.name)
                                                                : ConfusionMatrix{})}};
  }
  bool tau_ok = true;
  for (const auto& a : axes) tau_ok = tau_ok && a["within_25_percent"].get<bool>();
  const auto meets = [&](const char* test, const char* key, double target) {
    const nlohmann::json& v = per_test[test][key];
    return v.is_number() && v.get<double>() >= target;
  };
  nlohmann::json result = {
      {"schema", "graspscore.experiment.calibration/1"},
      {"command", o.command},
      {"objects", names},
      {"grasps_per_object", o.count},
      {"seed", o.seed},
      {"slide_directions", o.slide_directions},
      {"folds", cv.folds},
      {"fold_objects", fitted["fold_objects"]},
      {"pad_model", PadModelName(o.scene.pad.model)},
      {"scene", SceneOptionsToJson(o.scene)},
      {"probe_params", ProbeParamsToJson(o.probe)},
      {"grip_force_N", gripper.grip_force_N},
      {"prior", {{"tau_max_Nm", Vec3ToJson(prior.tau_max_Nm)},
                 {"margin_threshold", prior.margin_threshold},
                 {"source", prior_source}}},
      {"tau_max_probe", tau_pr},
      {"tau_max_calibrated", tau_cal},
      {"margin_threshold_calibrated", c.fit.limits.margin_threshold},
      {"lift_only_fit",
       c_lift ? nlohmann::json{{"tau_max_Nm", Vec3ToJson(c_lift->fit.limits.tau_max_Nm)},
                               {"margin_threshold", c_lift->fit.limits.margin_threshold},
                               {"kept_prior", {c_lift->fit.axes[0].kept_prior, c_lift->fit.axes[1].kept_prior,
                                               c_lift->fit.axes[2].kept_prior}},
                               {"per_fold", CalibrationToJson(*c_lift)["per_fold"]}}
              : nlohmann::json(nullptr)},
      {"slide_wedge",
       {{"condition", "table_friction * h > r: h = height of the grasp centre above the table, r = how far the "
                      "object's support on the table reaches ahead of the grasp centre along the slide"},
        {"slides", c.n_examples[static_cast<size_t>(TestKind::kSlide)]},
        {"wedging", wedges},
        {"wedging_failed", wedges_failed},
        {"failed", slides_failed},
        {"failed_within_probe_limits", probe_constant.by_test[static_cast<size_t>(TestKind::kSlide)].fp},
        {"balanced_accuracy_wedge_only", Ratio(BalancedAccuracy(wedge_only.all))},
        {"balanced_accuracy_wedge_and_grasp_probe", Ratio(BalancedAccuracy(wedge_and_probe.all))}}},
      {"axes", axes},
      {"lift", per_test["lift"]},
      {"hold", per_test["hold"]},
      {"slide", per_test["slide"]},
      {"all",
       {{"balanced_accuracy_before", Ratio(BalancedAccuracy(cv.before.all))},
        {"balanced_accuracy_after", Ratio(BalancedAccuracy(cv.after.all))},
        {"precision_recommended_before", Ratio(PrecisionStable(cv.before_recommended.all))},
        {"precision_recommended", Ratio(PrecisionStable(cv.after_recommended.all))}}},
      {"targets",
       {{"tau_within_25_percent_of_probe", tau_ok},
        {"lift_balanced_accuracy_0_90", meets("lift", "balanced_accuracy_after", kBalancedAccuracyTarget)},
        {"slide_balanced_accuracy_0_90", meets("slide", "balanced_accuracy_after", kBalancedAccuracyTarget)},
        {"lift_precision_recommended_0_95", meets("lift", "precision_recommended", kPrecisionTarget)},
        {"slide_precision_recommended_0_95", meets("slide", "precision_recommended", kPrecisionTarget)}}},
      {"examples", {{"lift", c.n_examples[0]}, {"hold", c.n_examples[1]}, {"slide", c.n_examples[2]},
                    {"without_probe", without_probe}}},
      {"outcomes", OutcomeCountsToJson(counts)},
      {"rollouts", total_rollouts},
      {"probed_grasps", total_probes},
      {"by_object", by_object},
      {"warnings", fitted["warnings"]},
      {"files", {{"limits", "limits.json"}, {"objects", "objects/<name>/{grasps.json, analysis.json, rollouts.jsonl, probe.jsonl}"}}},
      {"wall_s", Seconds(start)},
      {"run_now", {{"rollouts", rollouts_now}, {"probed_grasps", probes_now}}}};
  WriteJsonFile((dir / "calibration.json").string(), result);
  const std::string md = CalibrationMarkdown(result);
  {
    const fs::path path = dir / "calibration.md";
    std::FILE* f = std::fopen(path.string().c_str(), "wb");
    if (f == nullptr) ThrowInput(path.string(), "", "cannot open for writing");
    const bool ok = std::fwrite(md.data(), 1, md.size(), f) == md.size();
    if (std::fclose(f) != 0 || !ok) ThrowInput(path.string(), "", "write failed");
  }
  return result;
}

namespace {

double Num(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : std::nan(""); }

std::string Percent(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.0f %%", 100 * v);
  return buf;
}

// Why an axis' calibrated τmax is off the probe (a: the axis' entry, r: the document).
std::string AxisNote(const nlohmann::json& a, const nlohmann::json& r, size_t axis) {
  std::ostringstream s;
  const double probe = Num(a["probe_Nm"]);
  if (!a["identified"].get<bool>()) {
    s << "Not identified: no failure loads this axis above its limit (data bracket ["
      << Fixed(Num(a["bracket_lower_Nm"])) << ", "
      << (a["bracket_upper_Nm"].is_number() ? Fixed(Num(a["bracket_upper_Nm"])) : std::string("∞"))
      << "] N·m" << (a["kept_prior"].get<bool>() ? ", prior kept" : "")
      << "): the lift and slide loads of these objects stay below it. It would take tests that load "
         "it (heavier or longer objects, grasps far from the CoM along this axis).";
    return s.str();
  }
  const double q1 = Num(a["probe_q1_Nm"]), q3 = Num(a["probe_q3_Nm"]);
  if (r["lift_only_fit"].is_object()) {
    const double lift_only = Num(r["lift_only_fit"]["tau_max_Nm"][axis]);
    s << "Fitted on lift and hold alone: " << Fixed(lift_only, 3) << " N·m ("
      << Percent(lift_only / probe - 1) << " of the probe). ";
  }
  s << "The pooled fit also weighs the " << r["examples"]["slide"].get<int>()
    << " slides, whose failures come mostly from the table contact (see the slide row), not "
       "from this torque; the fit lowers the limit to reject them. ";
  if (std::isfinite(q1) && std::isfinite(q3) && q3 > 1.5 * q1)
    s << "Contact patch: the probed limit itself spreads over the grasps (IQR " << Fixed(q1) << "–"
      << Fixed(q3) << " N·m) with the grasp's width and contact length, so one threshold cannot sit "
         "at every grasp's limit; it would take a limit per grasp (F·(h + μ·w) about x, F·(l + μ·w) "
         "about z).";
  return s.str();
}

// Why a test's held-out balanced accuracy misses its target.
std::string TestNote(const nlohmann::json& r, const char* test) {
  const nlohmann::json& t = r[test];
  const nlohmann::json& e = t["held_out_errors"];
  std::ostringstream s;
  s << "Held-out errors: " << e["false_stable"].get<int>() << " predicted stable but failed ("
    << e["false_stable_slipped"].get<int>() << " slipped, " << e["false_stable_dropped"].get<int>()
    << " dropped, " << e["false_stable_rotated"].get<int>() << " rotated), "
    << e["false_unstable"].get<int>() << " predicted unstable but held. ";
  const double constant = Num(t["balanced_accuracy_probe_constant"]);
  const double per_grasp = Num(t["balanced_accuracy_probe_per_grasp"]);
  s << "Probed limits, no fit: BA " << Fixed(constant) << " with one τmax per axis, " << Fixed(per_grasp)
    << " with each grasp's own. ";
  if (std::isfinite(constant) && std::isfinite(per_grasp) && per_grasp > constant + 0.02)
    s << "Contact patch: the limit depends on the grasp (width, contact length), which one τmax per "
         "axis cannot follow; it would take a limit per grasp (e.g. F·(h + μ·w), F·(l + μ·w) about "
         "x, z). ";
  if (std::string(test) == "slide") {
    const nlohmann::json& w = r["slide_wedge"];
    s << "Dynamics of the table contact: " << w["failed"].get<int>() << " of " << w["slides"].get<int>()
      << " slides failed, " << w["failed_within_probe_limits"].get<int>()
      << " of them with their static torque within the probed limits; " << w["wedging_failed"].get<int>() << " of the "
      << w["wedging"].get<int>() << " slides that meet the wedge condition μ_t·h > r failed (BA of that "
         "condition alone "
      << Fixed(Num(w["balanced_accuracy_wedge_only"])) << ", with each grasp's probed limits "
      << Fixed(Num(w["balanced_accuracy_wedge_and_grasp_probe"]))
      << "): an object clamped high above its base tilts its leading edge into the table, the "
         "table's normal force grows far beyond the m·g the thesis assumes, and its friction with "
         "it. It would take the wedge check (or the table's normal force solved with the grasp's "
         "compliance) next to the torque test. ";
  } else {
    const double lift_only = Num(t["balanced_accuracy_after_lift_only_fit"]);
    s << "Fitted on lift and hold alone the held-out BA is " << Fixed(lift_only);
    if (std::isfinite(lift_only) && lift_only > Num(t["balanced_accuracy_after"]) + 0.02)
      s << ": the pooled fit is pulled down by the slides, whose failures the torque does not explain";
    s << ". ";
  }
  s << "What remains is slip (assumed away by the thesis; a force-closure check) and dynamics "
       "(the lift's acceleration, the object's fall when the table goes), which a static limit "
       "cannot predict.";
  return s.str();
}

}  // namespace

std::string CalibrationMarkdown(const nlohmann::json& r) {
  std::ostringstream md;
  md << "# Calibration on held-out objects\n\n";
  md << "`" << r["command"].get<std::string>() << "`\n\n";
  md << r["objects"].size() << " objects, " << r["grasps_per_object"].get<int>() << " proposed grasps each, "
     << r["rollouts"].get<int>() << " rollouts (lift, hold, " << r["slide_directions"].get<int>()
     << " slides), " << r["probed_grasps"].get<int>() << " probed grasps; pad model "
     << r["pad_model"].get<std::string>() << ", grip " << FormatNumber(r["grip_force_N"].get<double>())
     << " N; " << r["folds"].get<int>() << "-fold validation by object; prior τmax "
     << r["prior"]["tau_max_Nm"].dump() << " N·m (" << r["prior"]["source"].get<std::string>() << "); "
     << Fixed(r["wall_s"].get<double>(), 0) << " s for " << r["run_now"]["rollouts"].get<int>()
     << " rollouts and " << r["run_now"]["probed_grasps"].get<int>() << " probes run now (the rest were on disk).\n\n";

  md << "| figure | value | target | met | what the thesis' model leaves out |\n|---|---|---|---|---|\n";
  for (size_t k = 0; k < r["axes"].size(); ++k) {
    const nlohmann::json& a = r["axes"][k];
    const bool ok = a["within_25_percent"].get<bool>();
    md << "| τmax " << a["axis"].get<std::string>() << ": calibrated / probe [N·m] | "
       << Fixed(Num(a["calibrated_Nm"]), 3) << " / " << Fixed(Num(a["probe_Nm"]), 3) << " ("
       << Percent(Num(a["relative_to_probe"])) << ") | within 25 % | " << (ok ? "yes" : "no") << " | "
       << (ok ? (a["identified"].get<bool>() ? "" : "(met, but not identified by the rollouts) " + AxisNote(a, r, k))
              : AxisNote(a, r, k))
       << " |\n";
  }
  for (const char* test : {"lift", "slide"}) {
    const nlohmann::json& t = r[test];
    const double before = Num(t["balanced_accuracy_before"]), after = Num(t["balanced_accuracy_after"]);
    const bool ok = std::isfinite(after) && after >= kBalancedAccuracyTarget;
    md << "| " << test << ": held-out balanced accuracy, prior → calibrated | " << Fixed(before) << " → "
       << Fixed(after) << " | ≥ 0.90 | " << (ok ? "yes" : "no") << " | " << (ok ? "" : TestNote(r, test)) << " |\n";
  }
  for (const char* test : {"lift", "slide"}) {
    const nlohmann::json& t = r[test];
    const double p = Num(t["precision_recommended"]);
    const bool ok = std::isfinite(p) && p >= kPrecisionTarget;
    const nlohmann::json& rec = t["recommended_after"];
    md << "| " << test << ": held-out precision of recommended (margin ≤ m) | " << Fixed(p) << " ("
       << rec["tp"].get<int>() << " of " << rec["tp"].get<int>() + rec["fp"].get<int>() << ") | ≥ 0.95 | "
       << (ok ? "yes" : "no") << " | "
       << (ok ? "" : std::to_string(rec["fp"].get<int>()) + " recommended examples failed (" +
                         std::to_string(rec["fp_slipped"].get<int>()) + " slipped); " +
                         (std::string(test) == "slide"
                              ? "see the slide row above: the table contact's dynamics (wedging)"
                              : "fitted on lift and hold alone: " +
                                    Fixed(Num(t["precision_recommended_lift_only_fit"])) +
                                    "; the rest is slip and dynamics"))
       << " |\n";
  }

  md << "\n## Per test (held out)\n\n"
     << "| test | examples | BA prior | BA calibrated | BA probe τmax | BA per-grasp probe | precision stable | "
        "precision recommended | FP (slipped/dropped/rotated) | FN |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const char* test : {"lift", "hold", "slide"}) {
    const nlohmann::json& t = r[test];
    const nlohmann::json& e = t["held_out_errors"];
    md << "| " << test << " | " << t["n_examples"].get<int>() << " | " << Fixed(Num(t["balanced_accuracy_before"]))
       << " | " << Fixed(Num(t["balanced_accuracy_after"])) << " | "
       << Fixed(Num(t["balanced_accuracy_probe_constant"])) << " | "
       << Fixed(Num(t["balanced_accuracy_probe_per_grasp"])) << " | " << Fixed(Num(t["precision_stable_after"]))
       << " | " << Fixed(Num(t["precision_recommended"])) << " | " << e["false_stable"].get<int>() << " ("
       << e["false_stable_slipped"].get<int>() << "/" << e["false_stable_dropped"].get<int>() << "/"
       << e["false_stable_rotated"].get<int>() << ") | " << e["false_unstable"].get<int>() << " |\n";
  }
  md << "\nBA probe τmax: one limit per axis, the probe's medians, no fit (in-sample). BA per-grasp "
        "probe: each grasp judged against its own probed onset torques (sign by sign), no fit.\n";

  if (r["lift_only_fit"].is_object()) {
    const nlohmann::json& l = r["lift_only_fit"];
    md << "\nFit on lift and hold alone: τmax " << l["tau_max_Nm"].dump() << " N·m (prior kept per axis: "
       << l["kept_prior"].dump() << "), margin threshold " << Fixed(Num(l["margin_threshold"]), 3)
       << "; held-out lift BA " << Fixed(Num(r["lift"]["balanced_accuracy_after_lift_only_fit"]))
       << ", precision of recommended " << Fixed(Num(r["lift"]["precision_recommended_lift_only_fit"])) << ".\n";
  }
  {
    const nlohmann::json& w = r["slide_wedge"];
    md << "\nSlides and the wedge condition μ_t·h > r: " << w["wedging"].get<int>() << " of "
       << w["slides"].get<int>() << " slides meet it, " << w["wedging_failed"].get<int>() << " of them failed; "
       << w["failed"].get<int>() << " slides failed in all. BA of \"stable iff no wedge\": "
       << Fixed(Num(w["balanced_accuracy_wedge_only"])) << "; with each grasp's probed limits as well: "
       << Fixed(Num(w["balanced_accuracy_wedge_and_grasp_probe"])) << ".\n";
  }

  md << "\n## τmax per axis [N·m]\n\n| axis | prior | probe median | probe IQR | probe range | ramps "
        "(censored) | calibrated | per fold | data bracket |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& a : r["axes"]) {
    std::string folds;
    for (const auto& f : a["per_fold_Nm"]) folds += (folds.empty() ? "" : ", ") + Fixed(Num(f), 3);
    md << "| " << a["axis"].get<std::string>() << " | " << Fixed(Num(a["prior_Nm"]), 3) << " | "
       << Fixed(Num(a["probe_Nm"]), 3) << " | " << Fixed(Num(a["probe_q1_Nm"]), 3) << "–"
       << Fixed(Num(a["probe_q3_Nm"]), 3) << " | " << Fixed(Num(a["probe_min_Nm"]), 3) << "–"
       << Fixed(Num(a["probe_max_Nm"]), 3) << " | " << a["probe_ramps"].get<int>() << " ("
       << a["probe_censored"].get<int>() << ") | " << Fixed(Num(a["calibrated_Nm"]), 3) << " | " << folds
       << " | [" << Fixed(Num(a["bracket_lower_Nm"]), 3) << ", "
       << (a["bracket_upper_Nm"].is_number() ? Fixed(Num(a["bracket_upper_Nm"]), 3) : std::string("∞")) << "]"
       << (a["kept_prior"].get<bool>() ? " (prior kept)" : "") << " |\n";
  }
  md << "\nMargin threshold: " << Fixed(Num(r["margin_threshold_calibrated"]), 3) << " (prior "
     << Fixed(Num(r["prior"]["margin_threshold"]), 3) << ").\n";

  md << "\n## Per object\n\n| object | grasps | labelled | excluded | lift failed | slide failed | probe median "
        "x / y / z [N·m] | held-out BA (calibrated) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, ob] : r["by_object"].items()) {
    const nlohmann::json& p = ob["probe"];
    const auto failed = [&](const char* test) {
      const nlohmann::json& c = ob["outcomes"][test];
      int n = 0, bad = 0;
      for (const char* k : {"stable", "rotated", "slipped", "dropped"}) n += c.value(k, 0);
      for (const char* k : {"rotated", "slipped", "dropped"}) bad += c.value(k, 0);
      return std::to_string(bad) + "/" + std::to_string(n);
    };
    md << "| " << name << " | " << ob["grasps"].get<int>() << " | " << ob["labelled"].get<int>() << " | "
       << ob["excluded"].get<int>() << " | " << failed("lift") << " | " << failed("slide") << " | " << Fixed(Num(p["x"]["median_Nm"]), 3) << " / "
       << Fixed(Num(p["y"]["median_Nm"]), 3) << " / " << Fixed(Num(p["z"]["median_Nm"]), 3) << " | "
       << Fixed(Num(ob["held_out_after"]["balanced_accuracy"])) << " |\n";
  }
  if (!r["warnings"].empty()) {
    md << "\nWarnings:\n";
    for (const auto& w : r["warnings"]) md << "- " << w.get<std::string>() << "\n";
  }
  return md.str();
}

}  // namespace graspscore

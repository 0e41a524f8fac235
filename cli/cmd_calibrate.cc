// graspscore calibrate: fit τmax and the ranking margin threshold to rollout outcomes.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analyzer/agreement.h"
#include "analyzer/analysis.h"
#include "analyzer/calibration.h"
#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "cli/command.h"

namespace graspscore::cli {
namespace {

struct CalibrateArgs {
  std::vector<std::string> analyses;
  std::vector<std::string> rollouts;
  int folds = 5;
  std::string prior;
  double recall_floor = 0.5;
  bool exclude_slipped = false;
  std::string out;
};

// The prior limits from a graspscore.limits/1 or graspscore.gripper/1 file.
Limits ReadPrior(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  const auto it = j.is_object() ? j.find("schema") : j.end();
  const std::string schema = it != j.end() && it->is_string() ? it->get<std::string>() : "";
  GripperSpec spec;
  if (schema == "graspscore.gripper/1") {
    spec = GripperSpecFromJson(j, path);
  } else if (schema == "graspscore.limits/1") {
    ApplyLimits(path, spec);
  } else {
    ThrowInput(path, "schema",
               "expected \"graspscore.limits/1\" or \"graspscore.gripper/1\", got " +
                   (it != j.end() ? it->dump() : std::string("none")));
  }
  return Limits{spec.tau_max_Nm, spec.ranking.margin_threshold};
}

std::string Fixed(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + "]";
}

// "all a → b, lift a → b, ..." of one figure before and after.
template <typename Figure>
std::string BeforeAfter(const AgreementReport& before, const AgreementReport& after, Figure f) {
  std::string s = "all " + Fixed(f(before.all)) + " -> " + Fixed(f(after.all));
  for (int t = 0; t < kNumTestKinds; ++t) {
    const auto& b = before.by_test[static_cast<size_t>(t)];
    const auto& a = after.by_test[static_cast<size_t>(t)];
    if (a.Total() == 0) continue;
    s += std::string(", ") + TestKindName(static_cast<TestKind>(t)) + " " + Fixed(f(b)) + " -> " +
         Fixed(f(a));
  }
  return s;
}

int RunCalibrate(const CalibrateArgs& args) {
  if (args.analyses.size() != args.rollouts.size())
    ThrowInput("--rollouts", "",
               "expected one rollouts file per --analysis (" + std::to_string(args.analyses.size()) +
                   "), got " + std::to_string(args.rollouts.size()));
  PairingOptions pairing;
  pairing.slipped_is_unstable = !args.exclude_slipped;
  std::vector<LabelledExample> examples;
  nlohmann::json inputs = nlohmann::json::array();
  std::vector<std::string> warnings;
  Limits prior;
  std::string prior_source;
  int excluded = 0;
  for (size_t i = 0; i < args.analyses.size(); ++i) {
    const Analysis analysis = ReadAnalysis(args.analyses[i]);
    const Limits from_analysis{analysis.gripper.tau_max_Nm, analysis.gripper.ranking.margin_threshold};
    if (i == 0) {
      prior = from_analysis;
      prior_source = "the limits of " + args.analyses[0] + " (" + analysis.gripper.tau_max_source + ")";
    } else if (args.prior.empty() && (from_analysis.tau_max_Nm != prior.tau_max_Nm ||
                                      from_analysis.margin_threshold != prior.margin_threshold)) {
      warnings.push_back(args.analyses[i] + " was analysed with other limits than " +
                         args.analyses[0] + "; the prior is the latter's");
    }
    const Pairing p = PairRollouts(analysis, args.analyses[i], ReadRollouts(args.rollouts[i]),
                                   args.rollouts[i], pairing);
    excluded += p.excluded;
    inputs.push_back({{"analysis", args.analyses[i]},
                      {"rollouts", args.rollouts[i]},
                      {"object", p.examples.empty() ? analysis.object_name : p.examples[0].object},
                      {"n_examples", p.examples.size()},
                      {"excluded", p.excluded},
                      {"outcomes", OutcomeCountsToJson(p.outcomes)}});
    examples.insert(examples.end(), p.examples.begin(), p.examples.end());
  }
  if (!args.prior.empty()) {
    prior = ReadPrior(args.prior);
    prior_source = args.prior;
  }
  if (examples.empty())
    ThrowInput(args.rollouts.empty() ? "--rollouts" : args.rollouts[0], "",
               "no labelled examples (every rollout infeasible, sim_error or excluded)");
  CalibrationParams params;
  params.folds = args.folds;
  params.recall_floor = args.recall_floor;
  const Calibration c = Calibrate(examples, prior, params);

  std::ostringstream source;
  source << "graspscore calibrate: " << examples.size() << " labelled examples (lift "
         << c.n_examples[0] << ", hold " << c.n_examples[1] << ", slide " << c.n_examples[2]
         << ") on " << c.n_objects << " objects, " << c.cross_validation.folds
         << "-fold validation by object; prior " << Vec(prior.tau_max_Nm) << " N·m, margin "
         << FormatNumber(prior.margin_threshold) << " from " << prior_source;
  nlohmann::json doc = LimitsToJson(c, source.str());
  nlohmann::json& fitted = doc["fitted"];
  fitted["inputs"] = std::move(inputs);
  fitted["excluded"] = excluded;
  fitted["slipped"] = args.exclude_slipped ? "excluded" : "unstable";
  fitted["prior"]["source"] = prior_source;
  for (const auto& w : warnings) fitted["warnings"].push_back(w);
  WriteJsonFile(args.out, doc);

  for (const auto& w : fitted["warnings"]) std::cerr << "graspscore: warning: " << w.get<std::string>() << '\n';
  std::cout << "calibrated on " << examples.size() << " examples (lift " << c.n_examples[0]
            << ", hold " << c.n_examples[1] << ", slide " << c.n_examples[2] << ") from "
            << c.n_objects << " objects; " << excluded << " rollouts excluded\n"
            << "tau_max = " << Vec(c.fit.limits.tau_max_Nm) << " N·m (prior "
            << Vec(prior.tau_max_Nm) << "), margin_threshold = "
            << FormatNumber(c.fit.limits.margin_threshold) << " (prior "
            << FormatNumber(prior.margin_threshold) << ")\n";
  const CrossValidation& cv = c.cross_validation;
  if (cv.folds > 0) {
    std::cout << "held-out (" << cv.folds << " folds by object), prior -> fitted:\n"
              << "  balanced accuracy: " << BeforeAfter(cv.before, cv.after, BalancedAccuracy)
              << "\n  precision of stable: " << BeforeAfter(cv.before, cv.after, PrecisionStable)
              << "\n  precision of recommended: "
              << BeforeAfter(cv.before_recommended, cv.after_recommended, PrecisionStable) << '\n';
  }
  std::cout << "wrote " << args.out << '\n';
  return 0;
}

void AddCalibrate(CLI::App& app, Runner& run) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the per-axis torque limits and the ranking margin threshold to rollout outcomes "
      "(max balanced accuracy, k-fold validation by object)");
  cmd->add_option("--analysis", args->analyses,
                  "graspscore.analysis/1 file; repeat with one --rollouts each (one per object)")
      ->required();
  cmd->add_option("--rollouts", args->rollouts,
                  "graspscore.rollout/1 JSON-lines file of the matching --analysis")
      ->required();
  cmd->add_option("--folds", args->folds, "k of k-fold validation by object (default 5)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--prior", args->prior,
                  "starting limits: a graspscore.limits/1 or graspscore.gripper/1 file "
                  "(default: the limits of the first analysis)");
  cmd->add_option("--recall-floor", args->recall_floor,
                  "margin threshold: least recall of stable examples among recommended "
                  "(default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--exclude-slipped", args->exclude_slipped,
                "leave slipped rollouts out instead of labelling them unstable");
  cmd->add_option("--out", args->out, "limits file to write (graspscore.limits/1)")->required();
  cmd->callback([args, &run] { run = [args] { return RunCalibrate(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("calibrate", AddCalibrate);

}  // namespace graspscore::cli

// graspscore run: the whole job on one object — propose, analyze, validate, calibrate,
// report.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "analyzer/agreement.h"
#include "analyzer/analysis.h"
#include "analyzer/calibration.h"
#include "analyzer/json_util.h"
#include "analyzer/proposer.h"
#include "cli/command.h"
#include "cli/common.h"
#include "mjcf/scene.h"
#include "renders/report.h"
#include "validator/batch.h"

namespace graspscore::cli {
namespace {

struct RunArgs {
  std::string object = "hammer";
  std::optional<double> mass_kg;
  std::string gripper;
  std::string limits;
  int count = 40;
  std::uint64_t seed = 1;
  double table_friction = 0.5;
  int slide_directions = 8;
  int threads = 0;
  int min_examples_per_class = 5;
  std::string out = "graspscore-report";
};

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Prints a pipeline step on stderr: "[2/5] analyze ...".
void Step(int i, int n, const std::string& what) {
  std::cerr << "[" << i << "/" << n << "] " << what << '\n';
}

int RunRun(const RunArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const int steps = 5;
  std::filesystem::create_directories(args.out);
  const std::filesystem::path dir(args.out);
  auto path = [&](const char* name) { return (dir / name).string(); };
  const GripperSpec gripper = LoadGripperArg(args.gripper, args.limits);
  const ObjectModel object = LoadObjectArg(args.object, args.mass_kg);

  Step(1, steps, "propose " + std::to_string(args.count) + " grasps on " + object.name);
  ProposerParams pp;
  pp.count = args.count;
  pp.seed = args.seed;
  const Proposal proposal = ProposeGrasps(object, gripper, pp);
  const std::vector<Grasp> grasps = ProposalGrasps(proposal);
  WriteGrasps(path("grasps.json"), grasps, object.name);
  if (const std::string s = ShortfallMessage(proposal, pp, gripper); !s.empty())
    std::cerr << "graspscore: run: " << s << '\n';

  Step(2, steps, "analyze lift and slide torques of " + std::to_string(grasps.size()) + " grasps");
  AnalysisOptions ao;
  ao.table_friction = args.table_friction;
  const Analysis analysis = AnalyzeGrasps(object, gripper, grasps, ao);
  WriteJsonFile(path("analysis.json"), AnalysisToJson(analysis));

  Step(3, steps, "validate in MuJoCo: lift, hold and " + std::to_string(args.slide_directions) +
                     " slides per grasp");
  SceneOptions so;
  so.table_friction = args.table_friction;
  const Scene scene = BuildScene(object, gripper, so);
  const ValidatorParams vp;
  BatchOptions bo;
  bo.threads = args.threads > 0 ? args.threads
                                : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bo.seed = args.seed;
  bo.tests = MakeTests(true, true, true, args.slide_directions);
  if (StderrIsTerminal())
    bo.progress = [](const BatchProgress& p) {
      std::cerr << "\r      " << p.grasps_done << "/" << p.grasps_total << " grasps, "
                << p.rollouts_done << "/" << p.rollouts_total << " rollouts, "
                << static_cast<int>(p.elapsed_s) << " s" << std::flush;
    };
  std::vector<RolloutResult> results;
  {
    RolloutWriter writer(path("rollouts.jsonl"), false);
    const RecordContext context{object.name, PadModelName(so.pad.model), args.seed};
    RunBatch(scene, vp, grasps, bo, [&](const RolloutResult& r) {
      writer.Write(RolloutToJson(r, context));
      results.push_back(r);
    });
    if (StderrIsTerminal()) std::cerr << '\n';
  }
  const std::vector<RolloutRecord> records = RolloutRecords(results);

  Step(4, steps, "calibrate torque limits on the rollouts");
  const Pairing pairing = PairRollouts(analysis, path("analysis.json"), records,
                                       path("rollouts.jsonl"), PairingOptions{});
  int stable = 0;
  for (const LabelledExample& e : pairing.examples) stable += e.stable;
  const int unstable = static_cast<int>(pairing.examples.size()) - stable;
  std::optional<nlohmann::json> limits;
  if (stable >= args.min_examples_per_class && unstable >= args.min_examples_per_class) {
    Limits prior;
    prior.tau_max_Nm = gripper.tau_max_Nm;
    prior.margin_threshold = gripper.ranking.margin_threshold;
    const Calibration c = Calibrate(pairing.examples, prior, CalibrationParams{});
    limits = LimitsToJson(c, "graspscore run on " + object.name + " (in-sample: one object)");
    WriteJsonFile(path("limits.json"), *limits);
  } else {
    std::cerr << "      not enough data to calibrate (" << stable << " stable and " << unstable
              << " unstable rollouts; " << args.min_examples_per_class
              << " of each needed): keeping tau_max from " << gripper.tau_max_source << '\n';
  }

  Step(5, steps, "render the report");
  ReportInput ri;
  ri.analysis = &analysis;
  ri.analysis_source = path("analysis.json");
  ri.rollouts = &records;
  ri.rollouts_source = path("rollouts.jsonl");
  if (limits) {
    ri.limits = &*limits;
    ri.limits_source = path("limits.json");
  }
  ri.scene = &scene;
  ri.object = &object;
  ri.validator = &vp;
  ri.seed = args.seed;
  const ReportSummary report = WriteReport(ri, ReportOptions{}, args.out);

  int lift = 0, slide = 0;
  for (const auto& g : analysis.grasps) {
    lift += g.lift.stable;
    slide += g.slide.stable;
  }
  const AgreementReport agree = Agreement(pairing.examples, gripper.tau_max_Nm);
  std::cout << object.name << " (" << FormatNumber(object.props_O.mass_kg) << " kg): "
            << grasps.size() << " grasps, " << lift << " analysed stable for lifting, " << slide
            << " for sliding (tau_max " << gripper.tau_max_Nm.transpose() << " N·m)\n"
            << "rollouts: " << results.size() << "; analysis vs. physics balanced accuracy "
            << FormatNumber(BalancedAccuracy(agree.all)) << " (lift "
            << FormatNumber(BalancedAccuracy(agree.by_test[static_cast<size_t>(TestKind::kLift)]))
            << ", slide "
            << FormatNumber(BalancedAccuracy(agree.by_test[static_cast<size_t>(TestKind::kSlide)]))
            << ")\n";
  if (limits)
    std::cout << "calibrated tau_max: " << (*limits)["tau_max_Nm"].dump() << " N·m, margin threshold "
              << (*limits)["margin_threshold"].dump() << " (" << path("limits.json") << ")\n";
  for (const std::string& n : report.notes) std::cout << "note: " << n << '\n';
  std::cout << "report: " << report.index_html << " (" << static_cast<int>(SecondsSince(t0))
            << " s in all)\n";
  return 0;
}

void AddRun(CLI::App& app, Runner& run) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "The whole job on one object: propose, analyze, validate, calibrate, report");
  cmd->add_option("--object", args->object, ObjectHelp() + " (default hammer)");
  cmd->add_option("--mass", args->mass_kg, "object mass [kg] (required for a bare mesh)");
  cmd->add_option("--gripper", args->gripper, "graspscore.gripper/1 spec (default: shipped Fetch)");
  cmd->add_option("--limits", args->limits, "graspscore.limits/1 file to analyse with");
  cmd->add_option("--count", args->count, "grasps to propose (default 40)")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", args->seed, "random seed of proposer and rollouts (default 1)");
  cmd->add_option("--table-friction", args->table_friction, "object-table friction (default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--slide-directions", args->slide_directions,
                  "slide rollouts per grasp, θ_k = 2πk/K (default 8)")
      ->check(CLI::Range(1, 360));
  cmd->add_option("--threads", args->threads, "rollout threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--out", args->out, "output folder (default ./graspscore-report)");
  cmd->footer(
      "Writes grasps.json, analysis.json, rollouts.jsonl (flushed per rollout), limits.json "
      "(when the rollouts hold enough stable and unstable outcomes to fit) and index.html with "
      "its images into --out.");
  cmd->callback([args, &run] { run = [args] { return RunRun(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("run", AddRun);

}  // namespace graspscore::cli

// graspscore run: the whole job on one object — propose, analyze, and write the results.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "analyzer/analysis.h"
#include "analyzer/json_util.h"
#include "analyzer/proposer.h"
#include "cli/command.h"
#include "cli/common.h"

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
  std::string out = "graspscore-report";
};

// Prints a pipeline step on stderr: "[2/5] analyze ...".
void Step(int i, int n, const std::string& what) {
  std::cerr << "[" << i << "/" << n << "] " << what << '\n';
}

int RunRun(const RunArgs& args) {
  const int steps = 2;
  std::filesystem::create_directories(args.out);
  const std::filesystem::path dir(args.out);
  const GripperSpec gripper = LoadGripperArg(args.gripper, args.limits);
  const ObjectModel object = LoadObjectArg(args.object, args.mass_kg);

  Step(1, steps, "propose " + std::to_string(args.count) + " grasps on " + object.name);
  ProposerParams pp;
  pp.count = args.count;
  pp.seed = args.seed;
  const Proposal proposal = ProposeGrasps(object, gripper, pp);
  const std::vector<Grasp> grasps = ProposalGrasps(proposal);
  WriteGrasps((dir / "grasps.json").string(), grasps, object.name);
  if (const std::string s = ShortfallMessage(proposal, pp, gripper); !s.empty())
    std::cerr << "graspscore: run: " << s << '\n';

  Step(2, steps, "analyze lift and slide torques");
  AnalysisOptions ao;
  ao.table_friction = args.table_friction;
  const Analysis analysis = AnalyzeGrasps(object, gripper, grasps, ao);
  WriteJsonFile((dir / "analysis.json").string(), AnalysisToJson(analysis));

  int lift = 0, slide = 0;
  for (const auto& g : analysis.grasps) {
    lift += g.lift.stable;
    slide += g.slide.stable;
  }
  std::cout << object.name << " (" << object.props_O.mass_kg << " kg): " << grasps.size()
            << " grasps, " << lift << " stable for lifting, " << slide
            << " stable for sliding (tau_max " << gripper.tau_max_Nm.transpose() << " N·m)\n";
  std::cout << "recommended for lifting:";
  for (const auto& g : analysis.grasps)
    if (g.recommended_lift) std::cout << ' ' << g.grasp.id << " (margin " << FormatNumber(g.lift.margin) << ")";
  std::cout << "\nwrote " << (dir / "grasps.json").string() << ", " << (dir / "analysis.json").string()
            << '\n';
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
  cmd->add_option("--out", args->out, "output folder (default ./graspscore-report)");
  cmd->callback([args, &run] { run = [args] { return RunRun(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("run", AddRun);

}  // namespace graspscore::cli

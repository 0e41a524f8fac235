// graspscore propose: antipodal grasp candidates on an object, collision-checked against
// the object and the table at its resting pose.
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>

#include "analyzer/grasp.h"
#include "analyzer/json_util.h"
#include "analyzer/proposer.h"
#include "cli/command.h"
#include "cli/common.h"

namespace graspscore::cli {
namespace {

struct ProposeArgs {
  ObjectFileArgs object_file;
  std::string object;
  std::optional<double> mass_kg;
  std::string gripper;
  bool strict_inertia = false;
  ProposerParams params;
  std::string out;
};

int RunPropose(const ProposeArgs& args) {
  const GripperSpec gripper = LoadGripperArg(args.gripper, "", args.strict_inertia);
  const ObjectModel object = LoadObjectArg(args.object, args.mass_kg, args.object_file, OutputFolder(args.out));
  const Proposal proposal = ProposeGrasps(object, gripper, args.params);
  WriteGrasps(args.out, ProposalGrasps(proposal), object.name);
  std::cout << "proposed " << proposal.candidates.size() << " grasps on " << object.name
            << " (seed " << args.params.seed << ", mu " << FormatNumber(args.params.friction)
            << ", " << proposal.stats.surface_samples << " surface samples); wrote " << args.out
            << '\n';
  const std::string shortfall = ShortfallMessage(proposal, args.params, gripper);
  if (!shortfall.empty()) std::cerr << "graspscore: propose: " << shortfall << '\n';
  return 0;
}

void AddPropose(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ProposeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "propose",
      "Antipodal grasp candidates: contact pairs inside the friction cone, several approach "
      "directions each, gripper checked against the object and the table, spread over the "
      "object and scored by antipodal quality (not by the CoM)");
  cmd->footer(
      "Writes the grasps it finds, best score first (ids g0001, ...). Finding fewer than "
      "--count, or none at all (e.g. an object too wide for the gripper's opening), is not an "
      "error: the set is written, the reason goes to stderr, and the exit code is 0. Bad "
      "input exits with 2. The same arguments give the same file.");
  cmd->add_option("--object", args->object, ObjectHelp())->required();
  cmd->add_option("--mass", args->mass_kg, "object mass [kg] (required for a bare mesh)")
      ->check(RangeCheck(ranges::kMassKg));
  AddObjectFileOptions(cmd, args->object_file);
  cmd->add_option("--count", args->params.count, "number of grasps wanted (default 100)")
      ->check(RangeCheck(ranges::kProposalCount));
  cmd->add_option("--seed", args->params.seed, "random seed (default 1)")
      ->check(SeedCheck());
  cmd->add_option("--friction", args->params.friction,
                  "pad-object friction coefficient mu; contact normals must lie within atan(mu) "
                  "of the closing line (default 0.5)")
      ->check(RangeCheck(ranges::kProposerFriction));
  cmd->add_option("--max-samples", args->params.max_surface_samples,
                  "surface points drawn at most (default 20000)")
      ->check(CLI::Range(1, 100000000));
  AddGripperOption(cmd, args->gripper, args->strict_inertia, GripperHelp());
  cmd->add_option("--out", args->out, "grasp set to write (graspscore.grasps/1)")->required();
  cmd->callback([args, &run] { run = [args] { return RunPropose(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("propose", AddPropose);

}  // namespace graspscore::cli

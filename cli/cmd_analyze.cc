// graspscore analyze: the torque analysis of a grasp set.
#include <iostream>
#include <optional>

#include "analyzer/analysis.h"
#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "cli/command.h"
#include "cli/common.h"

namespace graspscore::cli {
namespace {

struct AnalyzeArgs {
  ObjectFileArgs object_file;
  std::string object;
  std::optional<double> mass_kg;
  GraspFileArgs grasps;
  std::string gripper;
  std::string limits;
  double table_friction = 0.5;
  int slide_directions = 16;
  bool per_direction = false;
  std::string model;
  std::string out;
};

int RunAnalyze(const AnalyzeArgs& args) {
  CheckOutNotAnInput(args.out, {args.object, args.grasps.path, args.gripper, args.limits});
  const GripperSpec gripper = LoadGripperArg(args.gripper, args.limits);
  const ObjectModel object = LoadObjectArg(args.object, args.mass_kg, args.object_file, OutputFolder(args.out));
  const std::vector<Grasp> grasps = LoadGraspArg(args.grasps, gripper);
  AnalysisOptions options;
  options.table_friction = args.table_friction;
  options.slide_directions = args.slide_directions;
  options.per_direction = args.per_direction;
  options.model = ParseModelArg(args.model);
  const Analysis analysis = AnalyzeGrasps(object, gripper, grasps, options);
  WriteJsonFile(args.out, AnalysisToJson(analysis));
  int lift = 0, slide = 0, both = 0;
  for (const auto& g : analysis.grasps) {
    lift += g.lift.stable;
    slide += g.slide.stable;
    both += g.lift.stable && g.slide.stable;
  }
  std::cout << "analyzed " << analysis.grasps.size() << " grasps on " << object.name << " ("
            << FormatSig(object.props_O.mass_kg) << " kg): " << lift << " stable for lifting, " << slide
            << " for sliding, " << both << " for both; model " << TorqueModelName(analysis.model())
            << ", limits from " << gripper.tau_max_source << "; wrote " << args.out << '\n';
  return 0;
}

void AddAnalyze(CLI::App& app, Runner& run) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze", "Torque analysis of a grasp set: lift and slide stability, clusters, ranks");
  cmd->add_option("--object", args->object, ObjectHelp())->required();
  cmd->add_option("--mass", args->mass_kg, "object mass [kg] (required for a bare mesh)")
      ->check(RangeCheck(ranges::kMassKg));
  AddObjectFileOptions(cmd, args->object_file);
  AddGraspFileOptions(cmd, args->grasps);
  cmd->add_option("--gripper", args->gripper, GripperHelp());
  cmd->add_option("--limits", args->limits, "graspscore.limits/1 file from `graspscore calibrate`");
  cmd->add_option("--table-friction", args->table_friction,
                  "friction coefficient between object and table (default 0.5)")
      ->check(RangeCheck(ranges::kFriction));
  cmd->add_option("--slide-directions", args->slide_directions,
                  "number K of slide directions 2πk/K (default 16)")
      ->check(CLI::Range(1, 3600));
  cmd->add_flag("--per-direction", args->per_direction, "write τ_G of every slide direction");
  cmd->add_option("--model", args->model, ModelHelp());
  cmd->add_option("--out", args->out, "analysis file to write (graspscore.analysis/1)")
      ->required();
  cmd->callback([args, &run] { run = [args] { return RunAnalyze(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("analyze", AddAnalyze);

}  // namespace graspscore::cli

// graspscore report: the HTML report of an analysis, with rollouts and calibration when given.
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "analyzer/agreement.h"
#include "analyzer/analysis.h"
#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/object_io.h"
#include "cli/command.h"
#include "cli/common.h"
#include "mjcf/scene.h"
#include "renders/report.h"
#include "validator/params.h"

namespace graspscore::cli {
namespace {

struct ReportArgs {
  std::string analysis;
  std::string rollouts;
  std::string limits;
  std::string object;
  std::optional<double> mass_kg;
  std::string gripper;
  std::string params;
  std::string scene;
  std::string pad_model;
  std::uint64_t seed = 0;
  bool no_images = false;
  int width = 640;
  int height = 480;
  int max_glyphs = 30;
  int filmstrips = 4;
  std::string out;
};

bool IsBuiltin(const std::string& name) {
  const std::vector<std::string> names = BuiltinObjectNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

int RunReport(const ReportArgs& args) {
  const Analysis analysis = ReadAnalysis(args.analysis);
  std::optional<std::vector<RolloutRecord>> rollouts;
  if (!args.rollouts.empty()) rollouts = ReadRollouts(args.rollouts);
  std::optional<nlohmann::json> limits;
  if (!args.limits.empty()) {
    limits = ReadJsonFile(args.limits);
    GripperSpec checked = DefaultGripperSpec();  // the same checks as analyze --limits
    ApplyLimitsJson(*limits, args.limits, checked);
  }

  // The object: --object, else the analysis' object when it is a built-in one.
  std::optional<ObjectModel> object;
  if (!args.object.empty()) {
    object = LoadObjectArg(args.object, args.mass_kg);
    if (object->name != analysis.object_name)
      std::cerr << "graspscore: warning: --object is '" << object->name << "' but "
                << args.analysis << " analysed '" << analysis.object_name << "'\n";
  } else if (!args.no_images) {
    if (!IsBuiltin(analysis.object_name))
      ThrowInput(args.analysis, "object.name",
                 "'" + analysis.object_name +
                     "' is not a built-in object, so the report cannot draw it: pass --object "
                     "<file> (the object the analysis was made for) or --no-images");
    object = LoadObject(analysis.object_name, std::nullopt);
  }

  // The scene, with the analysis' limits on the shipped (or given) gripper geometry.
  std::optional<Scene> scene;
  ValidatorParams params;
  if (!args.params.empty()) params = ValidatorParamsFromJson(ReadJsonFile(args.params), args.params);
  if (object && !args.no_images) {
    GripperSpec gripper = LoadGripperArg(args.gripper, "");
    gripper.params = analysis.gripper.params;
    gripper.model = analysis.gripper.model;
    gripper.tau_max_source = analysis.gripper.tau_max_source;
    gripper.max_opening_m = analysis.gripper.max_opening_m;
    gripper.grip_force_N = analysis.gripper.grip_force_N;
    SceneOptions options =
        args.scene.empty() ? SceneOptions{} : SceneOptionsFromJson(ReadJsonFile(args.scene), args.scene);
    if (args.scene.empty()) options.table_friction = analysis.options.table_friction;
    if (!args.pad_model.empty()) options.pad.model = PadModelFromName(args.pad_model, "--pad-model", "");
    scene = BuildScene(*object, gripper, options);
  }

  ReportInput input;
  input.analysis = &analysis;
  input.analysis_source = args.analysis;
  if (rollouts) {
    input.rollouts = &*rollouts;
    input.rollouts_source = args.rollouts;
  }
  if (limits) {
    input.limits = &*limits;
    input.limits_source = args.limits;
  }
  input.scene = scene ? &*scene : nullptr;
  input.object = object ? &*object : nullptr;
  input.validator = &params;
  input.seed = args.seed;
  ReportOptions options;
  options.render.width_px = args.width;
  options.render.height_px = args.height;
  options.max_glyphs = args.max_glyphs;
  options.filmstrips = args.filmstrips;
  options.images = !args.no_images;
  const ReportSummary summary = WriteReport(input, options, args.out);
  std::cout << "wrote " << summary.index_html << " with " << summary.images.size() << " images";
  if (summary.renders > 0)
    std::cout << " (" << summary.renders << " renders in " << static_cast<int>(summary.render_ms)
              << " ms, filmstrip rollouts " << static_cast<int>(summary.filmstrip_sim_ms) << " ms)";
  std::cout << '\n';
  for (const std::string& n : summary.notes) std::cout << "  note: " << n << '\n';
  return 0;
}

void AddReport(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Self-contained HTML report (DIR/index.html + PNG images) of an analysis, its rollouts and "
      "a calibration");
  cmd->add_option("--analysis", args->analysis, "graspscore.analysis/1 file")->required();
  cmd->add_option("--rollouts", args->rollouts, "graspscore.rollout/1 JSON lines (outcomes, agreement)");
  cmd->add_option("--limits", args->limits, "graspscore.limits/1 file from `graspscore calibrate`");
  cmd->add_option("--object", args->object,
                  ObjectHelp() + "; needed to draw an object that is not built in");
  cmd->add_option("--mass", args->mass_kg, "object mass [kg] (for a bare mesh)")
      ->check(RangeCheck(ranges::kMassKg));
  cmd->add_option("--gripper", args->gripper,
                  "graspscore.gripper/1 spec whose geometry is drawn (default: shipped Fetch)");
  cmd->add_option("--params", args->params, "validator parameters JSON of the rollouts (filmstrips)");
  cmd->add_option("--scene", args->scene, "scene options JSON of the rollouts (filmstrips)");
  cmd->add_option("--pad-model", args->pad_model, "pad contact model of the rollouts: dome, box or grid")
      ->check(CLI::IsMember({"dome", "box", "grid"}));
  cmd->add_option("--seed", args->seed, "pose-noise seed of the rollouts (default 0)")
      ->check(SeedCheck());
  cmd->add_flag("--no-images", args->no_images, "write the report without rendering");
  cmd->add_option("--width", args->width, "image width [px] (default 640)")->check(CLI::Range(64, 4096));
  cmd->add_option("--height", args->height, "image height [px] (default 480)")->check(CLI::Range(64, 4096));
  cmd->add_option("--max-glyphs", args->max_glyphs, "grasps drawn per image (default 30)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--filmstrips", args->filmstrips, "disagreements shown as filmstrips (default 4)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--out", args->out, "report folder to write (created if needed)")->required();
  cmd->callback([args, &run] { run = [args] { return RunReport(*args); }; });
}

}  // namespace

GRASPSCORE_COMMAND("report", AddReport);

}  // namespace graspscore::cli

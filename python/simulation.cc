// The MuJoCo side: rollouts (threads, the GIL released), the probe and the report.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "analyzer/command_files.h"
#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "analyzer/ranges.h"
#include "mjcf/scene.h"
#include "renders/report_files.h"
#include "validator/batch.h"
#include "validator/probe.h"
#include "python/convert.h"

namespace graspscore::python {
namespace {

// The scene of an object: the gripper (shipped Fetch unless given), pad model, table friction.
Scene SceneFor(const ObjectModel& object, const std::optional<GripperSpec>& gripper, const std::string& pad_model,
               double table_friction) {
  SceneOptions o;
  o.pad.model = PadModelFromName(pad_model, "pad_model", "");
  CheckRange(table_friction, ranges::kFriction, "table_friction", "");
  o.table_friction = table_friction;
  return BuildScene(object, gripper ? *gripper : DefaultGripperSpec(), o);
}

ValidatorParams ParamsOf(const py::object& params) {
  return params.is_none() ? ValidatorParams{} : ValidatorParamsFromJson(FromPython(params, "params"), "params");
}

py::list Validate(const ObjectModel& object, const py::object& poses, const std::vector<double>& widths,
                  const std::vector<std::string>& ids, const std::optional<GripperSpec>& gripper,
                  const std::string& tests, int slide_directions, int threads, const py::object& seed_arg,
                  const std::optional<std::string>& out, bool resume, const std::string& pad_model,
                  double table_friction, const py::object& params) {
  const CommandFiles files;
  RecordInputs(object, gripper);
  const std::vector<Grasp> grasps = GraspsFrom(poses, widths, ids, gripper ? *gripper : DefaultGripperSpec());
  CheckSlideDirections(slide_directions);
  const std::uint64_t seed = SeedFrom(seed_arg, "seed");
  if (threads < 1) ThrowInput("threads", "", "must be ≥ 1, got " + std::to_string(threads));
  const ValidatorParams vp = ParamsOf(params);
  BatchOptions bo;
  bo.threads = threads;
  bo.seed = seed;
  bo.tests = MakeTests(ParseTests(tests, slide_directions, "tests"));
  nlohmann::json records = nlohmann::json::array();
  {
    py::gil_scoped_release release;
    const Scene scene = SceneFor(object, gripper, pad_model, table_friction);
    const RecordContext context{scene.object.name, PadModelName(scene.options.pad.model), seed};
    const auto keep = [&](const RolloutResult& r) { records.push_back(RolloutToJson(r, context)); };
    if (out)
      RunBatchToFile(scene, vp, grasps, bo, *out, resume, keep);
    else
      RunBatch(scene, vp, grasps, bo, keep);
  }
  return ToPython(records);
}

py::dict Probe(const ObjectModel& object, const py::object& poses, const std::vector<double>& widths,
               const std::vector<std::string>& ids, const std::optional<GripperSpec>& gripper, int threads,
               const py::object& seed_arg, const std::string& pad_model, const py::object& params) {
  const std::vector<Grasp> grasps = GraspsFrom(poses, widths, ids, gripper ? *gripper : DefaultGripperSpec());
  const std::uint64_t seed = SeedFrom(seed_arg, "seed");
  if (threads < 1) ThrowInput("threads", "", "must be ≥ 1, got " + std::to_string(threads));
  const ValidatorParams vp = ParamsOf(params);
  std::vector<GraspProbe> probes;
  {
    py::gil_scoped_release release;
    const Scene scene = SceneFor(object, gripper, pad_model, 0.5);
    ProbeGrasps(scene, vp, ProbeParams{}, grasps, threads, seed, {},
                [&](const GraspProbe& p) { probes.push_back(p); });
  }
  nlohmann::json list = nlohmann::json::array();
  for (const GraspProbe& p : probes) list.push_back(GraspProbeToJson(p));
  py::dict d;
  d["grasps"] = ToPython(list);
  d["summary"] = ToPython(ProbeSummaryToJson(SummarizeProbes(probes)));
  return d;
}

py::dict Report(const std::string& analysis, const std::string& out, const std::string& rollouts,
                const std::string& limits, const std::string& object, bool images) {
  const CommandFiles files;
  ReportFilesOptions o;
  o.analysis = analysis;
  o.rollouts = rollouts;
  o.limits = limits;
  o.object = object;
  o.report.images = images;
  o.out_dir = out;
  ReportSummary s;
  {
    py::gil_scoped_release release;
    s = WriteReportFromFiles(o);
  }
  py::dict d;
  d["index_html"] = s.index_html;
  d["images"] = s.images;
  d["notes"] = s.notes;
  return d;
}

}  // namespace

void AddSimulation(py::module_& m) {
  m.def("validate", &Validate, py::arg("obj"), py::arg("poses"), py::arg("widths") = std::vector<double>{},
        py::arg("ids") = std::vector<std::string>{}, py::arg("gripper") = py::none(),
        py::arg("tests") = "lift,hold,slide", py::arg("slide_directions") = 8, py::arg("threads") = 1,
        py::arg("seed") = 0, py::arg("out") = py::none(), py::arg("resume") = false, py::arg("pad_model") = "dome",
        py::arg("table_friction") = 0.5, py::arg("params") = py::none(),
        "MuJoCo rollouts of grasps X_OG (an (N, 4, 4) array) on the object's settled scene: one "
        "graspscore.rollout/1 record (a dict) per grasp and test, in canonical order whatever the thread "
        "count; with `out`, also streamed to that JSON-lines file as they finish (resumable). The GIL is "
        "released while the rollouts run on `threads` threads.");
  m.def("probe", &Probe, py::arg("obj"), py::arg("poses"), py::arg("widths") = std::vector<double>{},
        py::arg("ids") = std::vector<std::string>{}, py::arg("gripper") = py::none(), py::arg("threads") = 1,
        py::arg("seed") = 0, py::arg("pad_model") = "dome", py::arg("params") = py::none(),
        "The simulated gripper's torque limits on the given grasps: a couple ramp about ±x, ±y, ±z of each "
        "grasp until the object turns. Returns {grasps: [...], summary: per axis}.");
  m.def("report", &Report, py::arg("analysis"), py::arg("out"), py::arg("rollouts") = "", py::arg("limits") = "",
        py::arg("object") = "", py::arg("images") = true,
        "Writes the HTML report of an analysis file (with rollouts and limits files when given) into `out`.");
}

}  // namespace graspscore::python

#include "renders/filmstrip.h"

#include <cmath>

#include "renders/views.h"

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Corners of the gripper's boxes at X_WG.
std::vector<Eigen::Vector3d> GripperPoints_W(const GripperSpec& gripper, const Pose& X_WG,
                                             double width_m) {
  std::vector<Eigen::Vector3d> points;
  for (const GripperBox& b : GripperBoxesAt(gripper, width_m))
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d& h = b.half_extents_m;
      points.push_back(X_WG * (b.X_GB * Eigen::Vector3d((k & 1 ? 1 : -1) * h[0],
                                                        (k & 2 ? 1 : -1) * h[1],
                                                        (k & 4 ? 1 : -1) * h[2])));
    }
  return points;
}

// Renders the runner's current state: the hand visible, the table in a neutral colour.
Image RenderState(RenderContext& context, const Scene& scene, mjData* d, const FreeCamera& camera) {
  const mjModel* m = scene.model.get();
  mj_forward(m, d);
  ViewEdits edits;
  const std::vector<int> table = TableBodies(scene);
  for (int g = 0; g < m->ngeom; ++g)
    for (int b : table)
      if (m->geom_bodyid[g] == b) edits.geom_rgba[g] = {0.80f, 0.80f, 0.78f, 1.0f};
  return context.Render(m, d, camera, edits);
}

// The test a filmstrip shows: a slide goes in the one direction given.
TestSpec StripTest(TestKind test, double direction_deg) {
  TestSpec spec;
  spec.kind = test;
  if (test == TestKind::kSlide) {
    spec.direction_index = 0;
    spec.directions = 1;
    spec.direction_rad = direction_deg * kPi / 180.0;
  }
  return spec;
}

// A test cut short where the mid-test frame is taken, and that frame's label.
struct CutTest {
  ValidatorParams params;
  std::string label;
};

CutTest CutShort(const ValidatorParams& full, TestKind test) {
  CutTest cut{full, ""};
  switch (test) {
    case TestKind::kLift:
      cut.params.lift_hold_s = 0;
      cut.label = "top of the rise";
      break;
    case TestKind::kHold:
      cut.params.hold_time_s = 0.5 * full.hold_time_s;
      cut.label = "half the hold";
      break;
    case TestKind::kSlide:
      cut.params.slide_distance_m = 0.5 * full.slide_distance_m;
      cut.params.slide_hold_s = 0;
      cut.label = "hand at half the slide";
      break;
  }
  return cut;
}

// One camera for every frame: it frames the object and the hand (at X_WG, opened to width_m)
// before and after the test's motion of the hand, and looks at the object's long side.
FreeCamera StripCamera(const RenderSettings& settings, const Scene& scene,
                       const ValidatorParams& params, const TestSpec& spec, const Pose& X_WG,
                       double width_m, double elevation_deg) {
  std::vector<Eigen::Vector3d> points = ObjectPoints_W(scene.object, scene.X_WO_settled);
  for (const Eigen::Vector3d& p : GripperPoints_W(scene.gripper, X_WG, width_m))
    points.push_back(p);
  Eigen::Vector3d motion = Eigen::Vector3d::Zero();
  if (spec.kind == TestKind::kLift) motion = Eigen::Vector3d(0, 0, params.lift_height_m);
  if (spec.kind == TestKind::kSlide)
    motion = params.slide_distance_m * Eigen::Vector3d(std::cos(spec.direction_rad),
                                                       std::sin(spec.direction_rad), 0);
  const size_t n = points.size();
  for (size_t i = 0; i < n; ++i) points.push_back(points[i] + motion);
  const double azimuth = LongSideAzimuthDeg(ObjectPoints_W(scene.object, scene.X_WO_settled));
  return FitCamera(points, azimuth + 25.0, elevation_deg, settings, 0.9);
}

}  // namespace

Filmstrip RenderFilmstrip(RenderContext& context, const Scene& scene, const ValidatorParams& params,
                          const Grasp& grasp, TestKind test, double direction_deg,
                          const FilmstripOptions& options) {
  Filmstrip strip;
  strip.grasp_id = grasp.id;
  strip.test = test;
  strip.direction_deg = test == TestKind::kSlide ? direction_deg : 0.0;
  const TestSpec spec = StripTest(test, direction_deg);

  // The rollout as recorded.
  {
    RolloutRunner recorded(scene, params);
    const PreparedGrasp prepared = recorded.Prepare(grasp, options.seed);
    strip.feasible = prepared.feasible;
    strip.result = recorded.Run(prepared, spec);
    if (!prepared.feasible) return strip;
  }

  // The full test, played out to its end.
  ValidatorParams full = params;
  full.stop_when_decided = false;
  RolloutRunner runner(scene, full);
  const PreparedGrasp prepared = runner.Prepare(grasp, options.seed);
  if (!prepared.feasible) {
    strip.feasible = false;
    strip.played = runner.Run(prepared, spec);
    return strip;
  }
  const double width = prepared.opening_m > 0 ? prepared.opening_m : grasp.width_m;
  const FreeCamera camera = StripCamera(context.settings(), scene, params, spec, prepared.X_WG,
                                        width, options.elevation_deg);
  const double dt = scene.model->opt.timestep;

  strip.frames.push_back(
      {"after closing", 0.0, 0.0, RenderState(context, scene, runner.data(), camera)});

  const CutTest cut = CutShort(full, test);
  RolloutRunner cut_runner(scene, cut.params);
  const PreparedGrasp cut_prepared = cut_runner.Prepare(grasp, options.seed);
  if (cut_prepared.feasible) {
    const RolloutResult mid = cut_runner.Run(cut_prepared, spec);
    strip.frames.push_back({cut.label, mid.steps * dt, mid.rotation_rad,
                            RenderState(context, scene, cut_runner.data(), camera)});
  }

  strip.played = runner.Run(prepared, spec);
  strip.frames.push_back({"end of the test", strip.played.steps * dt, strip.played.rotation_rad,
                          RenderState(context, scene, runner.data(), camera)});
  return strip;
}

}  // namespace graspscore

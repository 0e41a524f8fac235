// Views of an analysed object: grasp glyphs (a gripper outline at X_WG) coloured by class or
// by torque, the class palette, and free cameras framed on the object.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"
#include "analyzer/pose.h"
#include "mjcf/scene.h"
#include "renders/image.h"
#include "renders/render_context.h"

namespace graspscore {

// What the analysis says a grasp is good for.
enum class GraspClass { kBoth = 0, kLiftOnly, kSlideOnly, kNeither };
inline constexpr int kNumGraspClasses = 4;

// The class of an analysed grasp from its lift and slide stability.
GraspClass ClassOf(const GraspAnalysis& g);

// "lift and slide", "lift only", "slide only", "neither".
const char* GraspClassLabel(GraspClass c);

// The class palette, from Okabe & Ito's colour-blind-safe set: both = bluish green #009E73,
// lift only = blue #0072B2, slide only = orange #E69F00, neither = vermillion #D55E00.
// Glyphs of "neither" are also drawn thinner, so the classes differ in more than hue.
std::array<float, 4> GraspClassColour(GraspClass c);

// "#rrggbb" of a colour with components in [0, 1].
std::string HexColour(const std::array<float, 4>& rgba);

// The thesis' torque colour: RGB = (|τx|/τmax_x, |τy|/τmax_y, |τz|/τmax_z), each clipped to
// [0, 1]: black = no torque, a saturated channel = that axis at or over its limit.
std::array<float, 4> TorqueColour(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm);

// Points bounding every part of an object (box corners, primitive bounding boxes, mesh
// vertices) in the world, with the object at X_WO.
std::vector<Eigen::Vector3d> ObjectPoints_W(const ObjectModel& object, const Pose& X_WO);

// The geometry of a grasp glyph, derived from the gripper's boxes (GripperBoxesAt): two bars
// along the fingers just outside the grasped surfaces (y = ±(width/2 + r)), a bar across their
// base, and a stem back along −x (the approach direction) half as long as the fingers.
struct GlyphShape {
  double finger_back_x_m = -0.029;  // finger bars span x ∈ [finger_back_x_m, finger_tip_x_m]
  double finger_tip_x_m = 0.031;
  double stem_length_m = 0.030;
};

// The glyph shape of a gripper spec.
GlyphShape GlyphShapeOf(const GripperSpec& gripper);

// The bars of one glyph at X_WG (finger opening width_m, bar half-thickness r_m) as boxes.
std::vector<DecorGeom> GraspGlyph(const GlyphShape& shape, const Pose& X_WG, double width_m,
                                  double r_m, const std::array<float, 4>& rgba);

// Points a glyph spans (its bar ends), for framing cameras.
std::vector<Eigen::Vector3d> GlyphPoints_W(const GlyphShape& shape, const Pose& X_WG,
                                           double width_m);

// Pixel position (x right, y down, from the top-left corner, pixel centres at +0.5) of a
// world point seen by a free camera; z_m receives its depth along the view axis.
Eigen::Vector2d ProjectToPixel(const FreeCamera& camera, const RenderSettings& settings,
                               const Eigen::Vector3d& p_W, double* z_m = nullptr);

// The world point at depth z_m along the view axis behind pixel `pixel` (ProjectToPixel's
// inverse).
Eigen::Vector3d BackProject(const FreeCamera& camera, const RenderSettings& settings, const Eigen::Vector2d& pixel,
                            double z_m);

// The camera's pose in the world: origin at its eye, x right, y down, z forward (the image's
// axes, as OpenCV's camera frame).
Pose CameraPose_W(const FreeCamera& camera);

// A camera at the given azimuth and elevation, aimed at the centre of `points` and as close as
// lets every point fall inside the central `fill` fraction of the image.
FreeCamera FitCamera(const std::vector<Eigen::Vector3d>& points, double azimuth_deg,
                     double elevation_deg, const RenderSettings& settings, double fill = 0.85);

// Azimuth [deg] for which a top view shows the points' longest horizontal extent across the
// image (principal axis of their x–y spread).
double LongSideAzimuthDeg(const std::vector<Eigen::Vector3d>& points);

// The table's body and every body below it (the table's visual geoms may sit in a child body).
std::vector<int> TableBodies(const Scene& scene);

// How grasp glyphs are coloured.
enum class GlyphColouring { kClass, kLiftTorque, kSlideTorque };

struct GraspViewOptions {
  double bar_px = 3.0;            // glyph bar thickness at the camera's look-at distance [px]
  double neither_bar_scale = 0.6; // "neither" glyphs are this much thinner (class colouring)
  bool show_table = true;
  std::array<float, 4> table_rgba{0.80f, 0.80f, 0.78f, 1.0f};  // neutral, so glyphs stand out
  bool shadows = false;           // glyph shadows would read as more glyphs
};

// The grasps of `indices` (into analysis.grasps) as glyphs on the object at rest in `scene`
// (X_WG = X_WO_settled · X_OG), hand hidden, seen from `camera`.
Image RenderGraspView(RenderContext& context, const Scene& scene, const Analysis& analysis,
                      const std::vector<int>& indices, GlyphColouring colouring,
                      const FreeCamera& camera, const GraspViewOptions& options = {});

// What a CoM view draws besides the object (all in the analysis' W).
struct ComViewMarks {
  std::vector<Eigen::Vector3d> cloud_W;           // the partial cloud the estimate came from
  Eigen::Vector3d estimate_W = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> true_W;          // when known
  int max_points = 1500;                          // an even sample of the cloud beyond this
};
inline constexpr std::array<float, 4> kCloudRgba{0.0f, 0.45f, 0.70f, 1.0f};     // Okabe–Ito blue
inline constexpr std::array<float, 4> kEstimateRgba{0.90f, 0.62f, 0.0f, 1.0f};  // orange
inline constexpr std::array<float, 4> kTrueComRgba{0.0f, 0.62f, 0.45f, 1.0f};   // bluish green

// The object at rest in `scene` drawn translucent, the cloud's points as small dots, the
// estimated CoM and the true one as spheres; marks in the analysis' W are moved with the object
// to where the scene has it (X_WO_settled · X_WO⁻¹).
Image RenderComView(RenderContext& context, const Scene& scene, const Analysis& analysis, const ComViewMarks& marks,
                    const FreeCamera& camera);

// Up to max_count grasp indices for an overview: all when they fit, else every recommended
// grasp and an evenly spaced, deterministic sample of the rest (class proportions kept).
std::vector<int> SelectGlyphGrasps(const Analysis& analysis, int max_count);

// The two standard views of a scene's analysed grasps: a top view with the object's long
// side across the image, and an oblique view from 35° above the table.
FreeCamera TopCamera(const Scene& scene, const Analysis& analysis, const std::vector<int>& indices,
                     const RenderSettings& settings);
FreeCamera ObliqueCamera(const Scene& scene, const Analysis& analysis,
                         const std::vector<int>& indices, const RenderSettings& settings);

}  // namespace graspscore

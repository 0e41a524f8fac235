// Offscreen rendering of MuJoCo scenes with OSMesa (software OpenGL, no display): one owner of
// the OSMesa context and of MuJoCo's mjrContext, free cameras, and edits of the abstract scene
// (hidden bodies, colour overrides, extra decoration geoms such as grasp glyphs).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "analyzer/pose.h"
#include "mjcf/mj_util.h"
#include "renders/image.h"

namespace graspscore {

// OSMesa or OpenGL could not do what rendering needs (no context, no offscreen buffer).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Image size and quality; fixed for the lifetime of a RenderContext.
struct RenderSettings {
  int width_px = 640;            // image width [px]
  int height_px = 480;           // image height [px]
  int supersample = 2;           // antialiasing: drawn at this multiple of the size, averaged
  int shadow_map_px = 2048;      // shadow map size [px]
  double fovy_deg = 45.0;        // vertical field of view of every free camera [deg]
  double shadow_clip_m = 1.0;    // shadows are computed within this distance of the target [m]
  std::array<float, 3> background{0.957f, 0.957f, 0.957f};  // colour where nothing is drawn
  bool collision_parts = false;  // an object with visuals: draw its collision parts instead
};

// A MuJoCo free camera: it looks at `lookat` from `distance_m` away, from the direction given
// by azimuth (about world z, from +x) and elevation (negative: looking down), both in degrees,
// exactly as mjvCamera interprets them. The depth range is [0.02, 20] × distance_m.
struct FreeCamera {
  Eigen::Vector3d lookat_W = Eigen::Vector3d::Zero();  // [m]
  double distance_m = 1.0;                             // [m]
  double azimuth_deg = 90.0;                           // [deg]
  double elevation_deg = -45.0;                        // [deg]
};

// An extra geom drawn in a view (not part of the model), e.g. one bar of a grasp glyph.
struct DecorGeom {
  int type = mjGEOM_BOX;                          // mjtGeom
  Eigen::Vector3d size = Eigen::Vector3d::Zero(); // MuJoCo geom size (box: half extents) [m]
  Pose X_WD = Pose::Identity();                   // pose in the world
  std::array<float, 4> rgba{1, 1, 1, 1};
  float emission = 0.1f;                          // self-illumination, keeps colours legible [-]
};

// Changes to the drawn scene that leave the model and its data untouched.
struct ViewEdits {
  std::vector<int> hidden_bodies;                  // model geoms of these bodies are not drawn
  std::map<int, std::array<float, 4>> geom_rgba;   // model geom id → colour drawn instead
  std::vector<DecorGeom> decor;                    // drawn after the model's geoms
  bool shadows = true;                             // the key light casts shadows
};

// What a depth camera sees: the depth along the view axis and the model geom drawn at each
// pixel, rows from the top.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth_m;  // [m]; +inf where nothing is drawn
  std::vector<int> geom;       // model geom id, or -1 (nothing, or a decoration)

  float DepthAt(int x, int y) const { return depth_m[static_cast<size_t>(y) * width + x]; }
  int GeomAt(int x, int y) const { return geom[static_cast<size_t>(y) * width + x]; }
};

// Owns the OSMesa context and MuJoCo's render context. Construct one per thread that renders
// (a process normally needs one); each Render call makes its context current first, so
// several instances may alternate on one thread. Throws RenderError when OSMesa cannot
// create or activate its context or MuJoCo gets no offscreen buffer.
class RenderContext {
 public:
  explicit RenderContext(const RenderSettings& settings = {});
  ~RenderContext();
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  const RenderSettings& settings() const { return settings_; }

  // Draws the state `d` of model `m` seen from `camera`, with `edits` applied. Uploads the
  // model's meshes and textures when m differs from the model of the previous call.
  // Deterministic: equal inputs give equal images.
  Image Render(const mjModel* m, mjData* d, const FreeCamera& camera,
               const ViewEdits& edits = {});

  // The depth and the geom at each pixel of the view Render would draw (no decorations): one
  // sample per pixel, not averaged. Depth z = zn / (1 − d·(1 − zn/zf)) from the depth buffer d.
  DepthImage RenderDepth(const mjModel* m, mjData* d, const FreeCamera& camera);

  // Number of images rendered and their total wall time [ms] (for reports of speed).
  int render_count() const { return render_count_; }
  double render_ms() const { return render_ms_; }

 private:
  struct OsMesa;  // the OSMesa context and its buffer (keeps GL headers out of this file)

  void MakeCurrent();
  void Bind(const mjModel& view);
  // Makes the context current, binds the view model and fills scn_ with the model's geoms
  // (room for extra_geoms more), no fog, skybox, reflection or segmentation; returns the view.
  mjModel PrepareScene(const mjModel* m, mjData* d, const FreeCamera& camera, int extra_geoms);

  RenderSettings settings_;
  std::unique_ptr<OsMesa> osmesa_;
  std::uint64_t model_fingerprint_ = 0;  // of the model whose assets con_ holds
  mjrContext con_;
  mjvScene scn_;
  int scn_capacity_ = 0;
  bool con_made_ = false;
  int render_count_ = 0;
  double render_ms_ = 0;
};

}  // namespace graspscore

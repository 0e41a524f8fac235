#include "renders/views.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graspscore {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Camera axes of a MuJoCo free camera (mjv_updateCamera): forward, up, right = forward × up.
void CameraAxes(const FreeCamera& c, Eigen::Vector3d* forward, Eigen::Vector3d* up,
                Eigen::Vector3d* right) {
  const double ca = std::cos(c.azimuth_deg * kDeg), sa = std::sin(c.azimuth_deg * kDeg);
  const double ce = std::cos(c.elevation_deg * kDeg), se = std::sin(c.elevation_deg * kDeg);
  *forward = Eigen::Vector3d(ce * ca, ce * sa, se);
  *up = Eigen::Vector3d(-se * ca, -se * sa, ce);
  *right = forward->cross(*up);
}

Pose BarPose(const Pose& X_WG, const Eigen::Vector3d& centre_G) {
  Pose X = X_WG;
  X.translation() = X_WG * centre_G;
  return X;
}

}  // namespace

std::vector<int> TableBodies(const Scene& scene) {
  const mjModel* m = scene.model.get();
  const int root = m->geom_bodyid[scene.ids.table_geom];
  std::vector<int> bodies;
  for (int b = 0; b < m->nbody; ++b)
    for (int a = b; a > 0; a = m->body_parentid[a])
      if (a == root) {
        bodies.push_back(b);
        break;
      }
  return bodies;
}

GraspClass ClassOf(const GraspAnalysis& g) {
  if (g.lift.stable && g.slide.stable) return GraspClass::kBoth;
  if (g.lift.stable) return GraspClass::kLiftOnly;
  if (g.slide.stable) return GraspClass::kSlideOnly;
  return GraspClass::kNeither;
}

const char* GraspClassLabel(GraspClass c) {
  switch (c) {
    case GraspClass::kBoth: return "lift and slide";
    case GraspClass::kLiftOnly: return "lift only";
    case GraspClass::kSlideOnly: return "slide only";
    case GraspClass::kNeither: return "neither";
  }
  return "?";
}

std::array<float, 4> GraspClassColour(GraspClass c) {
  switch (c) {
    case GraspClass::kBoth: return {0.0f, 158 / 255.0f, 115 / 255.0f, 1};
    case GraspClass::kLiftOnly: return {0.0f, 114 / 255.0f, 178 / 255.0f, 1};
    case GraspClass::kSlideOnly: return {230 / 255.0f, 159 / 255.0f, 0.0f, 1};
    case GraspClass::kNeither: return {213 / 255.0f, 94 / 255.0f, 0.0f, 1};
  }
  return {0, 0, 0, 1};
}

std::string HexColour(const std::array<float, 4>& rgba) {
  char s[8];
  const auto byte = [](float v) { return static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0f, 1.0f))); };
  std::snprintf(s, sizeof s, "#%02x%02x%02x", byte(rgba[0]), byte(rgba[1]), byte(rgba[2]));
  return s;
}

std::array<float, 4> TorqueColour(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm) {
  std::array<float, 4> c{0, 0, 0, 1};
  for (int i = 0; i < 3; ++i) {
    const double v = tau_max_Nm[i] > 0 ? std::abs(tau_G[i]) / tau_max_Nm[i] : 1.0;
    c[static_cast<size_t>(i)] = static_cast<float>(std::clamp(std::isfinite(v) ? v : 1.0, 0.0, 1.0));
  }
  return c;
}

std::vector<Eigen::Vector3d> ObjectPoints_W(const ObjectModel& object, const Pose& X_WO) {
  std::vector<Eigen::Vector3d> points;
  for (const Part& p : object.parts) {
    const Pose X_WP = X_WO * p.X_OP;
    if (p.shape == Shape::kMesh) {
      for (const Eigen::Vector3d& v : p.mesh.vertices) points.push_back(X_WP * v);
      continue;
    }
    Eigen::Vector3d h = p.size_m;
    switch (p.shape) {
      case Shape::kBox: break;
      case Shape::kCylinder: h = Eigen::Vector3d(p.size_m[0], p.size_m[0], p.size_m[1]); break;
      case Shape::kCapsule:
        h = Eigen::Vector3d(p.size_m[0], p.size_m[0], p.size_m[1] + p.size_m[0]);
        break;
      case Shape::kSphere: h = Eigen::Vector3d::Constant(p.size_m[0]); break;
      case Shape::kMesh: break;
    }
    for (int k = 0; k < 8; ++k)
      points.push_back(X_WP * Eigen::Vector3d((k & 1 ? 1 : -1) * h[0], (k & 2 ? 1 : -1) * h[1],
                                              (k & 4 ? 1 : -1) * h[2]));
  }
  return points;
}

GlyphShape GlyphShapeOf(const GripperSpec& gripper) {
  GlyphShape s;
  const std::vector<GripperBox> boxes = GripperBoxesAt(gripper, 0.0);
  if (boxes.size() >= 2) {
    const GripperBox& finger = boxes.back();
    const double cx = finger.X_GB.translation().x(), hx = finger.half_extents_m.x();
    if (hx > 0) {
      s.finger_back_x_m = cx - hx;
      s.finger_tip_x_m = cx + hx;
      s.stem_length_m = hx;
    }
  }
  return s;
}

std::vector<DecorGeom> GraspGlyph(const GlyphShape& shape, const Pose& X_WG, double width_m,
                                  double r_m, const std::array<float, 4>& rgba) {
  const double half_w = 0.5 * std::max(0.0, width_m);
  const double y_bar = half_w + r_m;
  const double x0 = shape.finger_back_x_m - r_m, x1 = shape.finger_tip_x_m;
  std::vector<DecorGeom> bars;
  const auto bar = [&](const Eigen::Vector3d& centre_G, const Eigen::Vector3d& half) {
    DecorGeom g;
    g.type = mjGEOM_BOX;
    g.size = half;
    g.X_WD = BarPose(X_WG, centre_G);
    g.rgba = rgba;
    g.rgba[3] = 1.0f;
    bars.push_back(g);
  };
  const double finger_half = 0.5 * (x1 - x0);
  bar({0.5 * (x0 + x1), y_bar, 0}, {finger_half, r_m, r_m});
  bar({0.5 * (x0 + x1), -y_bar, 0}, {finger_half, r_m, r_m});
  bar({x0, 0, 0}, {r_m, y_bar + r_m, r_m});
  bar({x0 - 0.5 * shape.stem_length_m, 0, 0}, {0.5 * shape.stem_length_m, r_m, r_m});
  return bars;
}

std::vector<Eigen::Vector3d> GlyphPoints_W(const GlyphShape& shape, const Pose& X_WG,
                                           double width_m) {
  const double y = 0.5 * std::max(0.0, width_m);
  const double x0 = shape.finger_back_x_m;
  return {X_WG * Eigen::Vector3d(shape.finger_tip_x_m, y, 0),
          X_WG * Eigen::Vector3d(shape.finger_tip_x_m, -y, 0),
          X_WG * Eigen::Vector3d(x0, y, 0), X_WG * Eigen::Vector3d(x0, -y, 0),
          X_WG * Eigen::Vector3d(x0 - shape.stem_length_m, 0, 0)};
}

Eigen::Vector2d ProjectToPixel(const FreeCamera& camera, const RenderSettings& settings,
                               const Eigen::Vector3d& p_W, double* z_m) {
  Eigen::Vector3d forward, up, right;
  CameraAxes(camera, &forward, &up, &right);
  const Eigen::Vector3d eye = camera.lookat_W - camera.distance_m * forward;
  const Eigen::Vector3d v = p_W - eye;
  const double z = v.dot(forward);
  if (z_m) *z_m = z;
  const double t = std::tan(0.5 * settings.fovy_deg * kDeg);
  const double aspect = static_cast<double>(settings.width_px) / settings.height_px;
  const double ndc_x = v.dot(right) / z / (t * aspect);
  const double ndc_y = v.dot(up) / z / t;
  return {0.5 * (ndc_x + 1.0) * settings.width_px, 0.5 * (1.0 - ndc_y) * settings.height_px};
}

Eigen::Vector3d BackProject(const FreeCamera& camera, const RenderSettings& settings, const Eigen::Vector2d& pixel,
                            double z_m) {
  Eigen::Vector3d forward, up, right;
  CameraAxes(camera, &forward, &up, &right);
  const Eigen::Vector3d eye = camera.lookat_W - camera.distance_m * forward;
  const double t = std::tan(0.5 * settings.fovy_deg * kDeg);
  const double aspect = static_cast<double>(settings.width_px) / settings.height_px;
  const double ndc_x = 2.0 * pixel.x() / settings.width_px - 1.0;
  const double ndc_y = 1.0 - 2.0 * pixel.y() / settings.height_px;
  return eye + z_m * (forward + ndc_x * t * aspect * right + ndc_y * t * up);
}

Pose CameraPose_W(const FreeCamera& camera) {
  Eigen::Vector3d forward, up, right;
  CameraAxes(camera, &forward, &up, &right);
  Pose X = Pose::Identity();
  X.linear().col(0) = right;
  X.linear().col(1) = -up;
  X.linear().col(2) = forward;
  X.translation() = camera.lookat_W - camera.distance_m * forward;
  return X;
}

FreeCamera FitCamera(const std::vector<Eigen::Vector3d>& points, double azimuth_deg,
                     double elevation_deg, const RenderSettings& settings, double fill) {
  FreeCamera cam;
  cam.azimuth_deg = azimuth_deg;
  cam.elevation_deg = elevation_deg;
  if (points.empty()) return cam;
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  cam.lookat_W = 0.5 * (lo + hi);
  const double radius = std::max(1e-3, 0.5 * (hi - lo).norm());
  // Every point inside the central `fill` of the image: the largest normalised image
  // coordinate falls with distance; bisect on it.
  const auto worst = [&](double distance) {
    FreeCamera c = cam;
    c.distance_m = distance;
    double w = 0;
    for (const Eigen::Vector3d& p : points) {
      double z = 0;
      const Eigen::Vector2d px = ProjectToPixel(c, settings, p, &z);
      if (z <= 0) return 1e9;
      w = std::max({w, std::abs(2 * px.x() / settings.width_px - 1),
                    std::abs(2 * px.y() / settings.height_px - 1)});
    }
    return w;
  };
  double near = 0.05 * radius, far = 50 * radius;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (near + far);
    (worst(mid) > fill ? near : far) = mid;
  }
  cam.distance_m = far;
  return cam;
}

double LongSideAzimuthDeg(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 90.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p.head<2>();
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector2d d = p.head<2>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d axis = eig.eigenvectors().col(1);  // largest eigenvalue last
  // A deterministic sign: the axis points into the half plane x > 0 (or y > 0 on x = 0).
  if (axis.x() < -1e-12 || (std::abs(axis.x()) <= 1e-12 && axis.y() < 0)) axis = -axis;
  const double phi = std::atan2(axis.y(), axis.x()) / kDeg;
  // A camera at azimuth φ + 90° has the image's right vector along φ.
  return phi + 90.0;
}

namespace {

// The edits every view of the object at rest starts from: the hand is not drawn.
ViewEdits HandHidden(const Scene& scene) {
  ViewEdits edits;
  edits.hidden_bodies = {scene.ids.gripper_body, scene.ids.finger_plus_body, scene.ids.finger_minus_body};
  return edits;
}

// The width one pixel spans at the camera's look-at distance [m].
double PixelSizeM(const FreeCamera& camera, const RenderSettings& rs) {
  return 2.0 * camera.distance_m * std::tan(0.5 * rs.fovy_deg * kDeg) / rs.height_px;
}

}  // namespace

Image RenderGraspView(RenderContext& context, const Scene& scene, const Analysis& analysis,
                      const std::vector<int>& indices, GlyphColouring colouring,
                      const FreeCamera& camera, const GraspViewOptions& options) {
  const mjModel* m = scene.model.get();
  DataPtr data = MakeData(m);
  ResetToSettled(scene, data.get());
  ViewEdits edits = HandHidden(scene);
  const std::vector<int> table = TableBodies(scene);
  if (!options.show_table) edits.hidden_bodies.insert(edits.hidden_bodies.end(), table.begin(), table.end());
  for (int g = 0; g < m->ngeom; ++g)
    if (std::find(table.begin(), table.end(), m->geom_bodyid[g]) != table.end())
      edits.geom_rgba[g] = options.table_rgba;
  edits.shadows = options.shadows;

  const double r = 0.5 * options.bar_px * PixelSizeM(camera, context.settings());
  const GlyphShape shape = GlyphShapeOf(scene.gripper);
  // Each grasp's own limits under the analysis' model.
  const auto limits_of = [&](const GraspAnalysis& g) -> Eigen::Vector3d {
    return g.tau_max_G.minCoeff() > 0 ? g.tau_max_G : analysis.gripper.params.tau_max_Nm;
  };
  for (int i : indices) {
    const GraspAnalysis& g = analysis.grasps.at(static_cast<size_t>(i));
    const Pose X_WG = scene.X_WO_settled * g.grasp.X_OG;
    const double width = g.grasp.width_m > 0 ? g.grasp.width_m : scene.gripper.max_opening_m;
    std::array<float, 4> rgba;
    double radius = r;
    switch (colouring) {
      case GlyphColouring::kClass:
        rgba = GraspClassColour(ClassOf(g));
        if (ClassOf(g) == GraspClass::kNeither) radius *= options.neither_bar_scale;
        break;
      case GlyphColouring::kLiftTorque: rgba = TorqueColour(g.lift.tau_G, limits_of(g)); break;
      case GlyphColouring::kSlideTorque: rgba = TorqueColour(g.slide.tau_G, limits_of(g)); break;
    }
    for (DecorGeom& bar : GraspGlyph(shape, X_WG, width, radius, rgba))
      edits.decor.push_back(std::move(bar));
  }
  return context.Render(m, data.get(), camera, edits);
}

Image RenderComView(RenderContext& context, const Scene& scene, const Analysis& analysis, const ComViewMarks& marks,
                    const FreeCamera& camera) {
  const mjModel* m = scene.model.get();
  DataPtr data = MakeData(m);
  ResetToSettled(scene, data.get());
  ViewEdits edits = HandHidden(scene);
  edits.shadows = false;
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == scene.ids.object_body) {
      const float* c = m->geom_rgba + 4 * g;
      edits.geom_rgba[g] = {c[0], c[1], c[2], 0.35f};
    }
  const Pose moved = scene.X_WO_settled * analysis.X_WO.inverse();
  const double pixel_m = PixelSizeM(camera, context.settings());
  const auto sphere = [&](const Eigen::Vector3d& p_W, double radius_m, const std::array<float, 4>& rgba) {
    DecorGeom d;
    d.type = mjGEOM_SPHERE;
    d.size = Eigen::Vector3d::Constant(radius_m);
    d.X_WD.translation() = moved * p_W;
    d.rgba = rgba;
    d.emission = 0.3f;
    edits.decor.push_back(d);
  };
  const std::size_t n = marks.cloud_W.size(), keep = std::min<std::size_t>(n, static_cast<std::size_t>(marks.max_points));
  for (std::size_t k = 0; k < keep; ++k) sphere(marks.cloud_W[k * n / keep], 1.5 * pixel_m, kCloudRgba);
  sphere(marks.estimate_W, 6.0 * pixel_m, kEstimateRgba);
  if (marks.true_W) sphere(*marks.true_W, 6.0 * pixel_m, kTrueComRgba);
  return context.Render(m, data.get(), camera, edits);
}

std::vector<int> SelectGlyphGrasps(const Analysis& analysis, int max_count) {
  const int n = static_cast<int>(analysis.grasps.size());
  std::vector<int> out;
  if (max_count <= 0) return out;
  if (n <= max_count) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  std::vector<char> chosen(static_cast<size_t>(n), 0);
  int count = 0;
  for (int i = 0; i < n && count < max_count; ++i) {
    const GraspAnalysis& g = analysis.grasps[static_cast<size_t>(i)];
    if (g.recommended_lift || g.recommended_slide) {
      chosen[static_cast<size_t>(i)] = 1;
      ++count;
    }
  }
  // Evenly spaced over each class, in proportion to its size (largest remainders).
  std::array<std::vector<int>, kNumGraspClasses> by_class;
  for (int i = 0; i < n; ++i)
    if (!chosen[static_cast<size_t>(i)])
      by_class[static_cast<size_t>(ClassOf(analysis.grasps[static_cast<size_t>(i)]))].push_back(i);
  const int rest = n - count, room = max_count - count;
  std::array<int, kNumGraspClasses> quota{};
  std::array<double, kNumGraspClasses> remainder{};
  int given = 0;
  for (size_t c = 0; c < by_class.size() && rest > 0; ++c) {
    const double share = static_cast<double>(room) * static_cast<double>(by_class[c].size()) / rest;
    quota[c] = static_cast<int>(std::floor(share));
    remainder[c] = share - quota[c];
    given += quota[c];
  }
  while (given < room) {
    size_t best = 0;
    for (size_t c = 1; c < by_class.size(); ++c)
      if (remainder[c] > remainder[best]) best = c;
    if (remainder[best] <= 0) break;
    ++quota[best];
    remainder[best] = 0;
    ++given;
  }
  for (size_t c = 0; c < by_class.size(); ++c) {
    const std::vector<int>& members = by_class[c];
    const int k = std::min(quota[c], static_cast<int>(members.size()));
    for (int j = 0; j < k; ++j)
      chosen[static_cast<size_t>(members[static_cast<size_t>(
          (static_cast<long>(j) * static_cast<long>(members.size())) / k)])] = 1;
  }
  for (int i = 0; i < n; ++i)
    if (chosen[static_cast<size_t>(i)]) out.push_back(i);
  return out;
}

namespace {

std::vector<Eigen::Vector3d> FramedPoints(const Scene& scene, const Analysis& analysis,
                                          const std::vector<int>& indices) {
  std::vector<Eigen::Vector3d> points = ObjectPoints_W(scene.object, scene.X_WO_settled);
  const GlyphShape shape = GlyphShapeOf(scene.gripper);
  for (int i : indices) {
    const GraspAnalysis& g = analysis.grasps.at(static_cast<size_t>(i));
    const double width = g.grasp.width_m > 0 ? g.grasp.width_m : scene.gripper.max_opening_m;
    for (const Eigen::Vector3d& p : GlyphPoints_W(shape, scene.X_WO_settled * g.grasp.X_OG, width))
      points.push_back(p);
  }
  return points;
}

}  // namespace

FreeCamera TopCamera(const Scene& scene, const Analysis& analysis, const std::vector<int>& indices,
                     const RenderSettings& settings) {
  const double az = LongSideAzimuthDeg(ObjectPoints_W(scene.object, scene.X_WO_settled));
  return FitCamera(FramedPoints(scene, analysis, indices), az, -90.0, settings);
}

FreeCamera ObliqueCamera(const Scene& scene, const Analysis& analysis,
                         const std::vector<int>& indices, const RenderSettings& settings) {
  const double az = LongSideAzimuthDeg(ObjectPoints_W(scene.object, scene.X_WO_settled));
  return FitCamera(FramedPoints(scene, analysis, indices), az + 20.0, -35.0, settings);
}

}  // namespace graspscore

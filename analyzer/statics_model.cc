#include "analyzer/statics_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspscore {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 1/λ, large when nothing holds.
double InverseMargin(double lambda) { return lambda > 0 ? 1.0 / lambda : kInf; }

// The weight's wrench about the grasp's pivot, in G.
Wrench WeightOf(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g) {
  const Pose X_WG = scene.X_WO * X_OG;
  return WeightWrench_G(X_WG.linear(), X_WG * g.pivot_G, scene.X_WO * scene.p_OC, scene.mass_kg);
}

// The table under the object sliding along θ, in G.
TableContact TableOf(const TorqueScene& scene, const Pose& X_OG, double theta_rad) {
  const Pose X_GW = (scene.X_WO * X_OG).inverse();
  TableContact t;
  for (const Eigen::Vector2d& q : scene.support.hull_W)
    t.points_G.push_back(X_GW * Eigen::Vector3d(q.x(), q.y(), scene.support.z_W));
  t.up_G = X_GW.linear() * Eigen::Vector3d::UnitZ();
  t.slide_G = X_GW.linear() * Eigen::Vector3d(std::cos(theta_rad), std::sin(theta_rad), 0);
  t.friction = scene.table_friction;
  return t;
}

}  // namespace

StaticsParams StaticsParamsOf(const TorqueScene& scene, const GraspLoadPoint& g) {
  StaticsParams p;
  p.grip_force_N = g.features.grip_force_N;
  p.friction = g.features.pad_friction;
  p.pad = scene.pad;
  return p;
}

LiftResult StaticsLift(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g) {
  const Pose X_WG = scene.X_WO * X_OG;
  LiftResult r;
  r.tau_G = LiftTorque_G(X_WG.linear(), X_WG * g.pivot_G, scene.X_WO * scene.p_OC, scene.mass_kg);
  r.margin = InverseMargin(PredictedCriticalWeight(scene, X_OG, g));
  r.stable = r.margin <= 1.0;
  return r;
}

SlideDirection StaticsSlideDirection(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g,
                                     double theta_rad) {
  const Pose X_WG = scene.X_WO * X_OG;
  const Eigen::Vector3d p_WP = X_WG * g.pivot_G, p_WC = scene.X_WO * scene.p_OC;
  SlideDirection d;
  d.tau_G = SlideTorque_G(X_WG.linear(), p_WP, p_WC, scene.mass_kg, scene.table_friction, theta_rad);
  d.normal_force_N = scene.mass_kg * kGravity;
  d.pitch_axis_G = X_WG.linear().transpose() * Eigen::Vector3d(-std::sin(theta_rad), std::cos(theta_rad), 0);
  const TableContact table = TableOf(scene, X_OG, theta_rad);
  const LeadingEdge edge = LeadingEdgeOf(g.pivot_G, table);
  d.wedge_friction = edge.reach_m > 0 && edge.height_m > 0 ? edge.reach_m / edge.height_m : kInf;
  d.jam_weight_Nm = scene.mass_kg * kGravity * edge.height_m;
  d.critical_friction = g.contact_set.found
                            ? CriticalTableFriction(g.contact_set, g.pivot_G, StaticsParamsOf(scene, g),
                                                    WeightOf(scene, X_OG, g), table, kMaxTableFriction, 0.01)
                            : 0.0;
  d.margin = d.critical_friction > 0 ? scene.table_friction / d.critical_friction : kInf;
  if (d.critical_friction >= kMaxTableFriction) d.critical_friction = kInf;  // held throughout
  return d;
}

Eigen::Vector3d StaticsLimits(const TorqueScene& scene, const GraspLoadPoint& g) {
  Eigen::Vector3d L = Eigen::Vector3d::Zero();
  if (!g.contact_set.found) return L;
  const StaticsParams p = StaticsParamsOf(scene, g);
  for (int i = 0; i < 3; ++i) {
    L[i] = kInf;
    for (double sign : {1.0, -1.0}) {
      Wrench couple;
      couple.moment_Nm[i] = sign;
      L[i] = std::min(L[i], CriticalLoadFactor(g.contact_set, g.pivot_G, p, {}, couple, kMaxCoupleNm).lambda);
    }
  }
  return L;
}

double PredictedCriticalWeight(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g) {
  return CriticalLoadFactor(g.contact_set, g.pivot_G, StaticsParamsOf(scene, g), {}, WeightOf(scene, X_OG, g),
                            kMaxWeightFactor)
      .lambda;
}

double PredictedCriticalCouple(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g, int axis,
                               int sign) {
  Wrench couple;
  couple.moment_Nm[axis] = sign;
  return CriticalLoadFactor(g.contact_set, g.pivot_G, StaticsParamsOf(scene, g), WeightOf(scene, X_OG, g), couple,
                            kMaxCoupleNm)
      .lambda;
}

}  // namespace graspscore

// The torque analysis: the load on a grasp when the object is lifted and when it is slid
// along the table, about the pivot where the pads hold the object and expressed in the
// gripper frame G, against the gripper's per-axis torque limits.
//
// Three models (analyzer/README.md, "Torque models"):
//   thesis   the thesis' model (ch. 3.3): constant limits τmax per axis; slides load the
//            grasp with the table's friction −μ_t·m·g·u at the CoM's projection.
//   table    the thesis' limits; slides with the table's normal force and friction at the
//            object's support region (quasi-static), which absorbs what it can of the
//            friction's moment and jams the object when μ_t·h reaches the support's reach.
//   contact  the table's slide model with limits that follow from the contacts: about x and
//            z the two pads' friction couple F·(c + μ·w), about y their torsion F·μ·c_y.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "analyzer/contacts.h"
#include "analyzer/model.h"
#include "analyzer/pose.h"

namespace graspscore {

inline constexpr double kGravity = 9.81;  // [m/s²]

// The grasp's torque limits about G's axes under a model [N·m]: the constant box, or
// (F·(c_x + μ·w), F·μ·c_y, F·(c_z + μ·w)) for the contact model.
Eigen::Vector3d GraspLimits(TorqueModel model, const ModelParams& params, const GraspFeatures& f);

// Lift: τ_G = R_WGᵀ ((p_WC − p_WP) × (0, 0, −m g)) about the pivot P [N·m].
Eigen::Vector3d LiftTorque_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                             const Eigen::Vector3d& p_WC, double mass_kg);

// The thesis' slide along u = (cos θ, sin θ, 0): F = −μ_t·m·g·u at (p_WC.x, p_WC.y, 0);
// τ_G = R_WGᵀ ((p − p_WP) × F) [N·m].
Eigen::Vector3d SlideTorque_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                              const Eigen::Vector3d& p_WC, double mass_kg, double table_friction,
                              double theta_rad);

// The table-aware slide along u (analyzer/README.md, "Sliding on the table"): the table's
// normal force N acts at a centre of pressure q in the support region, its friction −μ_t·N·u
// at q. Quasi-statically the table takes every moment about horizontal axes that a centre
// of pressure inside the support can balance: q = p'_P + μ_t·h·u + λ·(p'_C − p'_P)
// (primes: projections on the table, h: the pivot's height above the support), N = m·g/λ,
// with λ = 1 when that point is in the support and otherwise the nearest λ > 0 that keeps
// q in it. The load left on the grasp is then the yaw μ_t·m·g·s (s: the CoM's offset
// from the pivot across u). When no λ > 0 keeps q in the support the friction's moment
// tips the support's leading edge into the table: the object jams. μ* is the table
// friction at which this direction starts to jam (∞ when it never does).
struct TableSlide {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // load on the grasp about the pivot [N·m]
  double normal_force_N = 0.0;   // table's normal force N [N]
  double critical_friction = std::numeric_limits<double>::infinity();  // μ* [-]
  bool jammed = false;           // μ_t ≥ μ* (the torque is then the thesis' one)
};
TableSlide TableSlideLoad(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                          const Eigen::Vector3d& p_WC, double mass_kg, double table_friction,
                          double theta_rad, const SupportRegion& support);

// max_i |τ_G,i| / τmax_i (unitless; ≤ 1 is stable).
double TorqueMargin(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm);

// The jam share wedge_factor·μ_t / μ* (0 when μ* = ∞; ≥ 1 jams).
double JamIndex(double table_friction, double critical_friction, double wedge_factor);

// Slide direction angles θ_k = 2πk/K [rad], k = 0..K−1.
std::vector<double> SlideDirections(int K);

// Lift result for one grasp.
struct LiftResult {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // [N·m]
  double margin = 0.0;
  bool stable = false;
};

// One slide direction.
struct SlideDirection {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // load on the grasp [N·m]
  double normal_force_N = 0.0;                      // table's normal force [N]
  double critical_friction = std::numeric_limits<double>::infinity();  // μ* (table models)
  double margin = 0.0;  // max(torque margin, jam index)
};

// Slide result for one grasp over all K directions.
struct SlideResult {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // at the worst direction [N·m]
  int worst_direction = 0;                          // index k of the worst direction
  double margin = 0.0;                              // max over directions
  bool stable = false;
  bool jammed = false;                              // some direction jams
};

// Scene-level inputs shared by every grasp of an analysis.
struct TorqueScene {
  Pose X_WO = Pose::Identity();            // object resting pose
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  // CoM in O [m]
  double mass_kg = 0.0;
  double table_friction = 0.5;             // μ_t between object and table
  int slide_directions = 16;               // K
  TorqueModel model = TorqueModel::kThesis;
  ModelParams params;
  SupportRegion support;                   // the object's support on the table (in W)
};

// What an analysis knows of one grasp besides its pose.
struct GraspLoadPoint {
  Eigen::Vector3d pivot_G = Eigen::Vector3d::Zero();  // [m]
  GraspFeatures features;
};

// Lift analysis of a grasp X_OG in the scene.
LiftResult AnalyzeLift(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g);

// One slide direction θ of a grasp.
SlideDirection AnalyzeSlideDirection(const TorqueScene& scene, const Pose& X_OG,
                                     const GraspLoadPoint& g, double theta_rad);

// Slide analysis of a grasp over K directions; per_direction, when not null, receives
// every direction (size K).
SlideResult AnalyzeSlide(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g,
                         std::vector<SlideDirection>* per_direction = nullptr);

}  // namespace graspscore

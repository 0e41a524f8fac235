// The torque analysis of the thesis (ch. 3.3): gravity torque for lifting, table-friction
// torque for sliding, both about the grasp centre and expressed in the gripper frame G.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "analyzer/pose.h"

namespace graspscore {

inline constexpr double kGravity = 9.81;  // [m/s²]

// Lift: F = m·g·(0,0,−1) at the CoM; returns τ_G = R_WGᵀ ((p_WC − p_WG) × F) [N·m].
Eigen::Vector3d LiftTorque_G(const Pose& X_WG, const Eigen::Vector3d& p_WC, double mass_kg);

// Slide along u = (cos θ, sin θ, 0): F = −μ_t·m·g·u at (p_WC.x, p_WC.y, 0);
// returns τ_G = R_WGᵀ ((p − p_WG) × F) [N·m].
Eigen::Vector3d SlideTorque_G(const Pose& X_WG, const Eigen::Vector3d& p_WC, double mass_kg,
                              double table_friction, double theta_rad);

// max_i |τ_G,i| / τmax_i (unitless; ≤ 1 is stable).
double TorqueMargin(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm);

// Slide direction angles θ_k = 2πk/K [rad], k = 0..K−1.
std::vector<double> SlideDirections(int K);

// Lift result for one grasp.
struct LiftResult {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // [N·m]
  double margin = 0.0;
  bool stable = false;
};

// Slide result for one grasp over all K directions.
struct SlideResult {
  Eigen::Vector3d tau_G = Eigen::Vector3d::Zero();  // at the worst direction [N·m]
  int worst_direction = 0;                          // index k of the worst direction
  double margin = 0.0;                              // max over directions
  bool stable = false;
};

// Scene-level inputs shared by every grasp of an analysis.
struct TorqueScene {
  Pose X_WO = Pose::Identity();            // object resting pose
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();  // CoM in O [m]
  double mass_kg = 0.0;
  double table_friction = 0.5;             // μ_t between object and table
  Eigen::Vector3d tau_max_Nm{1, 1, 1};
  int slide_directions = 16;               // K
};

// Lift analysis of a grasp X_OG in the scene.
LiftResult AnalyzeLift(const TorqueScene& scene, const Pose& X_OG);

// Slide analysis of a grasp X_OG over K directions; per_direction_tau_G, when not null,
// receives τ_G for each θ_k (size K).
SlideResult AnalyzeSlide(const TorqueScene& scene, const Pose& X_OG,
                         std::vector<Eigen::Vector3d>* per_direction_tau_G = nullptr);

}  // namespace graspscore

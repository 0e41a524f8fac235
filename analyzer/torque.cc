#include "analyzer/torque.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace graspscore {
namespace {

// (cos θ_k, sin θ_k) for θ_k = 2πk/K, computed once per K and thread.
const std::vector<std::pair<double, double>>& DirectionTable(int K) {
  thread_local int cached_K = -1;
  thread_local std::vector<std::pair<double, double>> table;
  if (K != cached_K) {
    table.clear();
    for (double theta : SlideDirections(K)) table.emplace_back(std::cos(theta), std::sin(theta));
    cached_K = K;
  }
  return table;
}

}  // namespace

Eigen::Vector3d LiftTorque_G(const Pose& X_WG, const Eigen::Vector3d& p_WC, double mass_kg) {
  const Eigen::Vector3d F_W(0, 0, -mass_kg * kGravity);
  const Eigen::Vector3d tau_W = (p_WC - X_WG.translation()).cross(F_W);
  return X_WG.linear().transpose() * tau_W;
}

Eigen::Vector3d SlideTorque_G(const Pose& X_WG, const Eigen::Vector3d& p_WC, double mass_kg,
                              double table_friction, double theta_rad) {
  const Eigen::Vector3d u(std::cos(theta_rad), std::sin(theta_rad), 0.0);
  const Eigen::Vector3d F_W = -table_friction * mass_kg * kGravity * u;
  const Eigen::Vector3d p_W(p_WC.x(), p_WC.y(), 0.0);
  const Eigen::Vector3d tau_W = (p_W - X_WG.translation()).cross(F_W);
  return X_WG.linear().transpose() * tau_W;
}

double TorqueMargin(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm) {
  return tau_G.cwiseAbs().cwiseQuotient(tau_max_Nm).maxCoeff();
}

std::vector<double> SlideDirections(int K) {
  std::vector<double> theta(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) theta[static_cast<size_t>(k)] = 2.0 * std::numbers::pi * k / K;
  return theta;
}

LiftResult AnalyzeLift(const TorqueScene& scene, const Pose& X_OG) {
  const Pose X_WG = scene.X_WO * X_OG;
  LiftResult r;
  r.tau_G = LiftTorque_G(X_WG, scene.X_WO * scene.p_OC, scene.mass_kg);
  r.margin = TorqueMargin(r.tau_G, scene.tau_max_Nm);
  r.stable = r.margin <= 1.0;
  return r;
}

SlideResult AnalyzeSlide(const TorqueScene& scene, const Pose& X_OG,
                         std::vector<Eigen::Vector3d>* per_direction_tau_G) {
  const Pose X_WG = scene.X_WO * X_OG;
  const Eigen::Vector3d p_WC = scene.X_WO * scene.p_OC;
  // τ_W(θ) = (p − p_WG) × (−μ m g (cos θ, sin θ, 0)) is linear in (cos θ, sin θ):
  // τ_G(θ) = cos θ · a_G + sin θ · b_G, with a_G and b_G the torques for θ = 0 and π/2.
  const Eigen::Vector3d lever = Eigen::Vector3d(p_WC.x(), p_WC.y(), 0.0) - X_WG.translation();
  const double f = -scene.table_friction * scene.mass_kg * kGravity;
  const Eigen::Matrix3d R_GW = X_WG.linear().transpose();
  const Eigen::Vector3d a_G = R_GW * lever.cross(Eigen::Vector3d(f, 0, 0));
  const Eigen::Vector3d b_G = R_GW * lever.cross(Eigen::Vector3d(0, f, 0));
  const Eigen::Vector3d inv_max = scene.tau_max_Nm.cwiseInverse();
  SlideResult r;
  r.margin = -1.0;
  const int K = scene.slide_directions;
  if (per_direction_tau_G != nullptr) per_direction_tau_G->resize(static_cast<size_t>(K));
  const auto& directions = DirectionTable(K);
  for (int k = 0; k < K; ++k) {
    const auto [c, s] = directions[static_cast<size_t>(k)];
    const Eigen::Vector3d tau = c * a_G + s * b_G;
    const double m = tau.cwiseAbs().cwiseProduct(inv_max).maxCoeff();
    if (per_direction_tau_G != nullptr) (*per_direction_tau_G)[static_cast<size_t>(k)] = tau;
    if (m > r.margin) {
      r.margin = m;
      r.tau_G = tau;
      r.worst_direction = k;
    }
  }
  r.stable = r.margin <= 1.0;
  return r;
}

}  // namespace graspscore

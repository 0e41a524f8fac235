#include "analyzer/torque.h"

#include <cmath>
#include <numbers>
#include <utility>

namespace graspscore {
namespace {

constexpr double kSupportSlack_m = 5e-4;  // a point or line support is this wide [m]
constexpr double kFrictionCeiling = 1e3;   // μ* above this counts as never jamming [-]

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

// True when some λ > 0 puts o + λ·d in the support.
bool TableCanBalance(const SupportRegion& s, const Eigen::Vector2d& o, const Eigen::Vector2d& d) {
  const LineClip c = ClipLine(s.hull_W, o, d, kSupportSlack_m);
  return !c.empty() && c.hi > 0;
}

// μ* of one slide direction: the largest μ for which a centre of pressure
// p'_P + μ·h·u + λ·(p'_C − p'_P), λ > 0, lies in the support. NaN when not even μ = 0 has
// one (the support does not carry the CoM: the object is not at rest on it).
double CriticalFriction(const SupportRegion& s, const Eigen::Vector2d& p_P, double h,
                        const Eigen::Vector2d& D, const Eigen::Vector2d& u) {
  if (!TableCanBalance(s, p_P, D)) return std::nan("");
  if (h <= 0 || TableCanBalance(s, p_P + kFrictionCeiling * h * u, D))
    return std::numeric_limits<double>::infinity();
  double lo = 0, hi = kFrictionCeiling;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (TableCanBalance(s, p_P + mid * h * u, D) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

const char* TorqueModelName(TorqueModel model) {
  switch (model) {
    case TorqueModel::kThesis: return "thesis";
    case TorqueModel::kTable: return "table";
    case TorqueModel::kContact: return "contact";
  }
  return "?";
}

std::optional<TorqueModel> ParseTorqueModel(std::string_view name) {
  for (TorqueModel m : kTorqueModels)
    if (name == TorqueModelName(m)) return m;
  return std::nullopt;
}

Eigen::Vector3d GraspLimits(TorqueModel model, const ModelParams& p, const GraspFeatures& f) {
  if (model != TorqueModel::kContact) return p.tau_max_Nm;
  const double F = f.grip_force_N, mu = f.pad_friction, w = f.separation_m;
  const Eigen::Vector3d& c = p.contact_lever_m;
  return {F * (c.x() + mu * w), F * mu * c.y(), F * (c.z() + mu * w)};
}

Eigen::Vector3d LiftTorque_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                             const Eigen::Vector3d& p_WC, double mass_kg) {
  const Eigen::Vector3d F_W(0, 0, -mass_kg * kGravity);
  return R_WG.transpose() * (p_WC - p_WP).cross(F_W);
}

Eigen::Vector3d SlideTorque_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                              const Eigen::Vector3d& p_WC, double mass_kg, double table_friction,
                              double theta_rad) {
  const Eigen::Vector3d u(std::cos(theta_rad), std::sin(theta_rad), 0.0);
  const Eigen::Vector3d F_W = -table_friction * mass_kg * kGravity * u;
  const Eigen::Vector3d p_W(p_WC.x(), p_WC.y(), 0.0);
  return R_WG.transpose() * (p_W - p_WP).cross(F_W);
}

TableSlide TableSlideLoad(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                          const Eigen::Vector3d& p_WC, double mass_kg, double mu,
                          double theta_rad, const SupportRegion& support) {
  TableSlide r;
  const double mg = mass_kg * kGravity;
  const Eigen::Vector2d u(std::cos(theta_rad), std::sin(theta_rad));
  const Eigen::Vector2d P = p_WP.head<2>(), D = p_WC.head<2>() - P;
  const double h = p_WP.z() - support.z_W;
  r.critical_friction = CriticalFriction(support, P, h, D, u);
  r.normal_force_N = mg;
  if (!(mu < r.critical_friction)) {  // jams (or the support does not carry the object)
    r.jammed = !std::isnan(r.critical_friction);
    r.tau_G = SlideTorque_G(R_WG, p_WP, p_WC, mass_kg, mu, theta_rad);
    return r;
  }
  double lambda = 1.0;
  if (D.norm() > 1e-12) {
    const LineClip c = ClipLine(support.hull_W, P + mu * h * u, D, kSupportSlack_m);
    if (c.hi < 1.0) lambda = c.hi;
    else if (c.lo > 1.0) lambda = c.lo;
  }
  r.normal_force_N = mg / lambda;
  const Eigen::Vector2d q2 = P + mu * h * u + lambda * D;
  const Eigen::Vector3d q(q2.x(), q2.y(), support.z_W);
  const Eigen::Vector3d u3(u.x(), u.y(), 0.0);
  const double N = r.normal_force_N;
  const Eigen::Vector3d tau_W = (q - p_WP).cross(N * Eigen::Vector3d::UnitZ() - mu * N * u3) +
                                (p_WC - p_WP).cross(Eigen::Vector3d(0, 0, -mg));
  r.tau_G = R_WG.transpose() * tau_W;
  return r;
}

double TorqueMargin(const Eigen::Vector3d& tau_G, const Eigen::Vector3d& tau_max_Nm) {
  return tau_G.cwiseAbs().cwiseQuotient(tau_max_Nm).maxCoeff();
}

double JamIndex(double table_friction, double critical_friction, double wedge_factor) {
  if (!(critical_friction < std::numeric_limits<double>::infinity())) return 0.0;  // ∞ or NaN
  return critical_friction > 0 ? wedge_factor * table_friction / critical_friction
                               : std::numeric_limits<double>::infinity();
}

std::vector<double> SlideDirections(int K) {
  std::vector<double> theta(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) theta[static_cast<size_t>(k)] = 2.0 * std::numbers::pi * k / K;
  return theta;
}

LiftResult AnalyzeLift(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g) {
  const Pose X_WG = scene.X_WO * X_OG;
  LiftResult r;
  r.tau_G = LiftTorque_G(X_WG.linear(), X_WG * g.pivot_G, scene.X_WO * scene.p_OC, scene.mass_kg);
  r.margin = TorqueMargin(r.tau_G, GraspLimits(scene.model, scene.params, g.features));
  r.stable = r.margin <= 1.0;
  return r;
}

SlideDirection AnalyzeSlideDirection(const TorqueScene& scene, const Pose& X_OG,
                                     const GraspLoadPoint& g, double theta_rad) {
  const Pose X_WG = scene.X_WO * X_OG;
  const Eigen::Vector3d p_WP = X_WG * g.pivot_G, p_WC = scene.X_WO * scene.p_OC;
  const Eigen::Vector3d limits = GraspLimits(scene.model, scene.params, g.features);
  SlideDirection d;
  if (!KnowsTheTable(scene.model)) {
    d.tau_G = SlideTorque_G(X_WG.linear(), p_WP, p_WC, scene.mass_kg, scene.table_friction, theta_rad);
    d.normal_force_N = scene.mass_kg * kGravity;
    d.margin = TorqueMargin(d.tau_G, limits);
    return d;
  }
  const TableSlide t = TableSlideLoad(X_WG.linear(), p_WP, p_WC, scene.mass_kg,
                                      scene.table_friction, theta_rad, scene.support);
  d.tau_G = t.tau_G;
  d.normal_force_N = t.normal_force_N;
  d.critical_friction = t.critical_friction;
  d.margin = std::max(TorqueMargin(d.tau_G, limits),
                      JamIndex(scene.table_friction, t.critical_friction, scene.params.wedge_factor));
  return d;
}

SlideResult AnalyzeSlide(const TorqueScene& scene, const Pose& X_OG, const GraspLoadPoint& g,
                         std::vector<SlideDirection>* per_direction) {
  const int K = scene.slide_directions;
  SlideResult r;
  r.margin = -1.0;
  if (per_direction != nullptr) per_direction->resize(static_cast<size_t>(K));
  if (!KnowsTheTable(scene.model)) {
    // τ_G(θ) = (p − p_P) × (−μ m g (cos θ, sin θ, 0)) is linear in (cos θ, sin θ):
    // τ_G(θ) = cos θ · a_G + sin θ · b_G, with a_G and b_G the torques for θ = 0 and π/2.
    const Pose X_WG = scene.X_WO * X_OG;
    const Eigen::Vector3d p_WC = scene.X_WO * scene.p_OC;
    const Eigen::Vector3d lever = Eigen::Vector3d(p_WC.x(), p_WC.y(), 0.0) - X_WG * g.pivot_G;
    const double f = -scene.table_friction * scene.mass_kg * kGravity;
    const Eigen::Matrix3d R_GW = X_WG.linear().transpose();
    const Eigen::Vector3d a_G = R_GW * lever.cross(Eigen::Vector3d(f, 0, 0));
    const Eigen::Vector3d b_G = R_GW * lever.cross(Eigen::Vector3d(0, f, 0));
    const Eigen::Vector3d inv_max = GraspLimits(scene.model, scene.params, g.features).cwiseInverse();
    const auto& directions = DirectionTable(K);
    for (int k = 0; k < K; ++k) {
      const auto [c, s] = directions[static_cast<size_t>(k)];
      const Eigen::Vector3d tau = c * a_G + s * b_G;
      const double m = tau.cwiseAbs().cwiseProduct(inv_max).maxCoeff();
      if (per_direction != nullptr)
        (*per_direction)[static_cast<size_t>(k)] = {tau, scene.mass_kg * kGravity, std::numeric_limits<double>::infinity(), m};
      if (m > r.margin) {
        r.margin = m;
        r.tau_G = tau;
        r.worst_direction = k;
      }
    }
  } else {
    const std::vector<double> theta = SlideDirections(K);
    for (int k = 0; k < K; ++k) {
      const SlideDirection d = AnalyzeSlideDirection(scene, X_OG, g, theta[static_cast<size_t>(k)]);
      if (per_direction != nullptr) (*per_direction)[static_cast<size_t>(k)] = d;
      r.jammed |= JamIndex(scene.table_friction, d.critical_friction, scene.params.wedge_factor) >= 1.0;
      if (d.margin > r.margin) {
        r.margin = d.margin;
        r.tau_G = d.tau_G;
        r.worst_direction = k;
      }
    }
  }
  r.stable = r.margin <= 1.0;
  return r;
}

}  // namespace graspscore

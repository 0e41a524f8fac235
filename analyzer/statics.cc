#include "analyzer/statics.h"

#include <glpk.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "analyzer/torque.h"  // kGravity

namespace graspscore {
namespace {

// A linear programme in GLPK, maximising; rows and columns are 1-based as GLPK's.
class Lp {
 public:
  Lp() : lp_(glp_create_prob()) { glp_set_obj_dir(lp_, GLP_MAX); }
  ~Lp() { glp_delete_prob(lp_); }
  Lp(const Lp&) = delete;
  Lp& operator=(const Lp&) = delete;

  // A column with bounds (GLP_FR, GLP_LO, GLP_DB, GLP_FX).
  int AddCol(int type, double lo, double hi) {
    const int j = glp_add_cols(lp_, 1);
    glp_set_col_bnds(lp_, j, type, lo, hi);
    return j;
  }
  // A row Σ coef·x with bounds (GLP_FX: = lo; GLP_UP: ≤ hi).
  void AddRow(const std::map<int, double>& coefs, int type, double lo, double hi) {
    const int i = glp_add_rows(lp_, 1);
    glp_set_row_bnds(lp_, i, type, lo, hi);
    std::vector<int> ind(1);
    std::vector<double> val(1);
    for (const auto& [j, c] : coefs)
      if (c != 0) ind.push_back(j), val.push_back(c);
    glp_set_mat_row(lp_, i, static_cast<int>(ind.size()) - 1, ind.data(), val.data());
  }
  void SetObjective(int col, double c) { glp_set_obj_coef(lp_, col, c); }

  // Solves from the last basis within `iterations` simplex iterations; true when an optimum
  // was found (false: infeasible, or the iterations ran out).
  bool Solve(int iterations) {
    if (first_) {
      glp_scale_prob(lp_, GLP_SF_AUTO);
      glp_adv_basis(lp_, 0);
      first_ = false;
    }
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.meth = GLP_DUALP;
    parm.it_lim = iterations;
    if (glp_simplex(lp_, &parm) != 0) {  // a bad basis after the cuts: start again
      glp_adv_basis(lp_, 0);
      if (glp_simplex(lp_, &parm) != 0) return false;
    }
    if (glp_get_status(lp_) != GLP_OPT) return false;
    values_.resize(static_cast<size_t>(glp_get_num_cols(lp_)) + 1);
    for (size_t j = 1; j < values_.size(); ++j) values_[j] = glp_get_col_prim(lp_, static_cast<int>(j));
    return true;
  }
  // A column's value at the last optimum found.
  double Value(int col) const { return values_.at(static_cast<size_t>(col)); }

 private:
  glp_prob* lp_;
  bool first_ = true;
  std::vector<double> values_;
};

// Silences GLPK's terminal output once per thread (it is per thread in GLPK's environment).
void QuietGlpk() {
  thread_local bool quiet = false;
  if (!quiet) glp_term_out(GLP_OFF), quiet = true;
}

// The columns of one finger contact and the directions they act along, in G.
struct ContactCols {
  int fn = 0, f1 = 0, f2 = 0, tau = 0, roll_x = 0, roll_z = 0;
  Eigen::Vector3d n, t1, t2;
};

Eigen::Vector3d Orthogonalised(const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
  return (v - v.dot(n) * n).normalized();
}

// The statics of one load: the contact forces, optional table forces, and the equilibrium,
// grip and cone rows; the caller adds its load columns and objective.
class StaticsLp {
 public:
  StaticsLp(const ContactSet& set, const Eigen::Vector3d& pivot_G, const StaticsParams& p, bool moments)
      : p_(p), moments_(moments), pivot_(pivot_G) {
    QuietGlpk();
    mu_tau_ = p.pad.condim >= 4 ? TorsionalFriction(p.pad, p.friction) : 0.0;
    for (const FingerContact& c : set.contacts) AddContact(c);
  }

  // Adds a load column: x·(force, moment) enters the equilibrium.
  int AddLoadColumn(int type, double lo, double hi, const Wrench& per_unit) {
    const int j = lp_.AddCol(type, lo, hi);
    Accumulate(j, per_unit);
    return j;
  }
  // Adds a table support point's normal-force column (N ≥ 0, friction −μ_t·N·u).
  int AddTableColumn(const Eigen::Vector3d& s_G, const TableContact& t) {
    const Eigen::Vector3d f = t.up_G - t.friction * t.slide_G;
    return AddLoadColumn(GLP_LO, 0, 0, {f, (s_G - pivot_).cross(f)});
  }
  void AddRow(const std::map<int, double>& coefs, int type, double lo, double hi) { lp_.AddRow(coefs, type, lo, hi); }
  void SetObjective(int col, double c) { lp_.SetObjective(col, c); }

  // Closes the equilibrium against the fixed load w0 and solves with cutting planes.
  StaticsSolution Solve(const Wrench& w0) {
    for (int r = 0; r < 6; ++r) {
      if (r >= 3 && !moments_) break;
      const double rhs = -(r < 3 ? w0.force_N[r] : w0.moment_Nm[r - 3]);
      lp_.AddRow(eq_[r], GLP_FX, rhs, rhs);
    }
    lp_.AddRow(grip_, GLP_FX, 2 * p_.grip_force_N, 2 * p_.grip_force_N);
    StaticsSolution s;
    for (s.rounds = 1; s.rounds <= p_.max_cut_rounds; ++s.rounds) {
      if (!lp_.Solve(p_.simplex_iterations)) {
        s.converged = s.feasible;  // a later round that fails keeps the last optimum's λ (an upper bound)
        return s;
      }
      s.feasible = true;
      if (AddViolatedCuts() == 0) return s;
    }
    s.converged = false;
    return s;
  }
  double Value(int col) const { return lp_.Value(col); }

 private:
  void Accumulate(int col, const Wrench& w) {
    for (int r = 0; r < 3; ++r) eq_[r][col] += w.force_N[r];
    for (int r = 0; r < 3; ++r) eq_[3 + r][col] += w.moment_Nm[r];
  }

  void AddContact(const FingerContact& c) {
    ContactCols k;
    k.n = c.n_G;
    k.t1 = Orthogonalised(Eigen::Vector3d::UnitX(), k.n);
    k.t2 = Orthogonalised(Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(k.t1) * k.t1, k.n);
    const Eigen::Vector3d r = c.p_G - pivot_;
    k.fn = lp_.AddCol(GLP_LO, 0, 0);
    k.f1 = lp_.AddCol(GLP_FR, 0, 0);
    k.f2 = lp_.AddCol(GLP_FR, 0, 0);
    Accumulate(k.fn, {k.n, r.cross(k.n)});
    Accumulate(k.f1, {k.t1, r.cross(k.t1)});
    Accumulate(k.f2, {k.t2, r.cross(k.t2)});
    if (mu_tau_ > 0) {
      k.tau = lp_.AddCol(GLP_FR, 0, 0);
      Accumulate(k.tau, {Eigen::Vector3d::Zero(), k.n});
    }
    if (c.surface == ContactSurface::kDome) {  // the pressure's shift over the dome
      k.roll_x = lp_.AddCol(GLP_FR, 0, 0);
      k.roll_z = lp_.AddCol(GLP_FR, 0, 0);
      Accumulate(k.roll_x, {Eigen::Vector3d::Zero(), k.t1.cross(k.n)});
      Accumulate(k.roll_z, {Eigen::Vector3d::Zero(), k.t2.cross(k.n)});
      lp_.AddRow({{k.roll_x, 1}, {k.fn, -c.roll_m[0]}}, GLP_UP, 0, 0);
      lp_.AddRow({{k.roll_x, -1}, {k.fn, -c.roll_m[1]}}, GLP_UP, 0, 0);
      lp_.AddRow({{k.roll_z, 1}, {k.fn, -c.roll_m[2]}}, GLP_UP, 0, 0);
      lp_.AddRow({{k.roll_z, -1}, {k.fn, -c.roll_m[3]}}, GLP_UP, 0, 0);
    }
    const Eigen::Vector3d d(0, -c.finger, 0);  // the finger's closing direction
    grip_[k.fn] += k.n.dot(d);
    grip_[k.f1] += k.t1.dot(d);
    grip_[k.f2] += k.t2.dot(d);
    for (const Eigen::Vector3d& e : InitialDirections()) AddCut(k, e);
    cols_.push_back(k);
  }

  // Tangent planes of the unit ball the cone starts from: 8 in the tangent plane, the two
  // torsion poles, the 8 diagonals.
  static const std::vector<Eigen::Vector3d>& InitialDirections() {
    static const std::vector<Eigen::Vector3d> dirs = [] {
      std::vector<Eigen::Vector3d> d;
      for (int k = 0; k < 8; ++k) d.emplace_back(std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4), 0);
      d.emplace_back(0, 0, 1), d.emplace_back(0, 0, -1);
      for (int k = 0; k < 8; ++k)
        d.push_back(Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1).normalized());
      return d;
    }();
    return dirs;
  }

  // e·(f_1/μ, f_2/μ, τ/μ_τ) ≤ f_n.
  void AddCut(const ContactCols& k, const Eigen::Vector3d& e) {
    std::map<int, double> row{{k.f1, e.x() / p_.friction}, {k.f2, e.y() / p_.friction}, {k.fn, -1.0}};
    if (k.tau) row[k.tau] = e.z() / mu_tau_;
    lp_.AddRow(row, GLP_UP, 0, 0);
  }

  // Adds a tangent plane for every contact whose force lies outside its cone; returns how many.
  int AddViolatedCuts() {
    int added = 0;
    for (const ContactCols& k : cols_) {
      const Eigen::Vector3d v(lp_.Value(k.f1) / p_.friction, lp_.Value(k.f2) / p_.friction,
                              k.tau ? lp_.Value(k.tau) / mu_tau_ : 0.0);
      const double fn = lp_.Value(k.fn);
      if (v.norm() <= fn * (1 + p_.cone_tolerance) + 1e-9) continue;
      AddCut(k, v.normalized());
      ++added;
    }
    return added;
  }

  const StaticsParams& p_;
  bool moments_;
  Eigen::Vector3d pivot_;
  double mu_tau_ = 0;
  Lp lp_;
  std::array<std::map<int, double>, 6> eq_;
  std::map<int, double> grip_;
  std::vector<ContactCols> cols_;
};


// The most normal force the leading edge can take: with the contacts' moments balanced, or
// with their forces only (0 when nothing balances).
double MostEdgeForce(const ContactSet& set, const Eigen::Vector3d& pivot_G, const StaticsParams& p,
                     const Wrench& weight, const TableContact& t, const LeadingEdge& edge, bool moments) {
  StaticsLp lp(set, pivot_G, p, moments);
  std::vector<int> cols;
  for (const Eigen::Vector3d& s : edge.points_G) {
    cols.push_back(lp.AddTableColumn(s, t));
    lp.SetObjective(cols.back(), 1.0);
  }
  if (!lp.Solve(weight).feasible) return 0;
  double n = 0;
  for (int c : cols) n += lp.Value(c);
  return n;
}

}  // namespace

LeadingEdge LeadingEdgeOf(const Eigen::Vector3d& pivot_G, const TableContact& t) {
  LeadingEdge e;
  e.reach_m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& s : t.points_G) e.reach_m = std::max(e.reach_m, (s - pivot_G).dot(t.slide_G));
  for (const Eigen::Vector3d& s : t.points_G)
    if ((s - pivot_G).dot(t.slide_G) >= e.reach_m - 1e-3) {
      e.points_G.push_back(s);
      e.height_m = std::max(e.height_m, (pivot_G - s).dot(t.up_G));
    }
  return e;
}

StaticsSolution CriticalLoadFactor(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                                   const StaticsParams& params, const Wrench& w0, const Wrench& w1,
                                   double lambda_max) {
  StaticsSolution s;
  if (!contacts.found) return s;
  StaticsLp lp(contacts, pivot_G, params, true);
  const int lambda = lp.AddLoadColumn(GLP_DB, 0, lambda_max, w1);
  lp.SetObjective(lambda, 1.0);
  s = lp.Solve(w0);
  s.lambda = s.feasible ? std::clamp(lp.Value(lambda), 0.0, lambda_max) : 0.0;
  return s;
}

SlideStatics SlideStaticsAt(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                            const StaticsParams& params, const Wrench& weight, const TableContact& table) {
  SlideStatics out;
  if (!contacts.found || table.points_G.empty()) return out;
  {
    StaticsLp lp(contacts, pivot_G, params, true);
    std::map<int, double> total;
    for (const Eigen::Vector3d& s : table.points_G) total[lp.AddTableColumn(s, table)] = 1.0;
    const double mg = weight.force_N.norm();
    lp.AddRow(total, GLP_FX, mg, mg);
    out.holds = lp.Solve(weight).feasible;
  }
  const LeadingEdge edge = LeadingEdgeOf(pivot_G, table);
  out.jam_geometry = edge.reach_m > 0 && table.friction * edge.height_m > edge.reach_m;
  if (out.holds && out.jam_geometry) {
    const double with_moments = MostEdgeForce(contacts, pivot_G, params, weight, table, edge, true);
    const double forces_only = MostEdgeForce(contacts, pivot_G, params, weight, table, edge, false);
    out.jams = with_moments < (1 - 1e-3) * forces_only;
  }
  return out;
}

double CriticalTableFriction(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                             const StaticsParams& params, const Wrench& weight, TableContact table,
                             double mu_max, double tolerance) {
  const auto stable = [&](double mu) {
    table.friction = mu;
    return SlideStaticsAt(contacts, pivot_G, params, weight, table).stable();
  };
  if (stable(mu_max)) return mu_max;
  if (!stable(0)) return 0;
  double lo = 0, hi = mu_max;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

Wrench WeightWrench_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                      const Eigen::Vector3d& p_WC, double mass_kg) {
  const Eigen::Vector3d f_W(0, 0, -mass_kg * kGravity);
  return {R_WG.transpose() * f_W, R_WG.transpose() * (p_WC - p_WP).cross(f_W)};
}

}  // namespace graspscore

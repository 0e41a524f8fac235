// Grasp statics: whether the contacts the fingers hold the object with (analyzer/contact_set.h)
// can balance a load with forces inside the solver's friction cones, and the largest multiple
// of a load they can balance (its critical load factor λ*).
//
// Every contact carries a normal force f_n ≥ 0, a tangential force (f_1, f_2) and, with condim
// ≥ 4, a torsional moment τ about its normal, inside MuJoCo's elliptic cone
// ‖(f_1/μ, f_2/μ, τ/μ_τ)‖ ≤ f_n (μ the object's friction, μ_τ = (2/3)·μ·a the torsional
// friction of the scene's patch radius a; condim 3: τ = 0). A dome contact's pressure can also
// move over the dome as the object turns, which gives a moment of f_n times that shift about
// the pad's axes, at most the room the contact has before the rollouts' rotation criterion is
// reached or the pad ends (FingerContact::roll_m). The fingers' actuator squeezes with the grip
// force F on each finger through a coupling that keeps them centred, so the contact forces
// along the two fingers' closing directions add up to 2·F. The hand is rigid otherwise.
//
// The cone is handled exactly to a stated tolerance: GLPK's simplex solves the linear
// programme with the cone replaced by tangent planes (an outer polyhedral approximation),
// and planes are added where a contact's force lies outside the true cone until every force
// is within `cone_tolerance` of it (Kelley's cutting planes). λ* is then an upper bound within
// that tolerance.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "analyzer/contact_set.h"
#include "analyzer/pad.h"

namespace graspscore {

// A force and a moment on the object, in G, the moment about the grasp's pivot.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_Nm = Eigen::Vector3d::Zero();
  Wrench operator*(double s) const { return {force_N * s, moment_Nm * s}; }
  Wrench operator+(const Wrench& o) const { return {force_N + o.force_N, moment_Nm + o.moment_Nm}; }
};

// The contact parameters the statics reads: the scene's (one description for the scene and
// the analysis: analyzer/pad.h) and the grip.
struct StaticsParams {
  double grip_force_N = 100.0;     // squeeze of each finger [N]
  double friction = 0.8;           // pad–object μ [-]
  PadContact pad;                  // condim, patch radius a
  double cone_tolerance = 1e-3;    // a force may lie this share of f_n outside the cone [-]
  int max_cut_rounds = 40;         // rounds of planes per solve at most [-]
  int simplex_iterations = 5000;   // simplex iterations per round at most [-]
};

// The table under the object during a slide: where it supports the object (in G, about the
// pivot), its upward normal and the direction the object slides in (both in G), and μ_t.
struct TableContact {
  std::vector<Eigen::Vector3d> points_G;                  // support points [m]
  Eigen::Vector3d up_G = Eigen::Vector3d::UnitZ();        // the table's normal
  Eigen::Vector3d slide_G = Eigen::Vector3d::UnitX();     // unit, horizontal
  double friction = 0.5;                                  // μ_t [-]
};

struct StaticsSolution {
  bool feasible = false;    // the contacts balance the fixed load (λ = 0)
  double lambda = 0.0;      // the largest λ balanced (0 when not feasible)
  int rounds = 0;           // cutting-plane rounds
  bool converged = true;    // every force within the cone's tolerance at the end
};

// λ* = the largest λ ∈ [0, lambda_max] for which the contacts balance w0 + λ·w1 (loads on the
// object). `pivot_G` is the point moments are taken about.
StaticsSolution CriticalLoadFactor(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                                   const StaticsParams& params, const Wrench& w0, const Wrench& w1,
                                   double lambda_max);

// A slide at the table's friction: whether the contacts hold the object while the table
// carries its weight (normal forces ≥ 0 at the support points adding up to the weight, the
// object sliding: friction −μ_t·N·u at each), and whether it jams: when the friction's
// moment about the pivot from the leading support points exceeds their normal force's
// (μ_t·h > r), a grasp that gives lets that edge dig in and its normal force grows until
// the grasp gives way (the slide fails) or the fingers' friction lets the object ride up
// (it holds): fails when the most normal force the contacts balance at the leading edge is
// below the most their forces alone could take.
struct SlideStatics {
  bool holds = false;   // balanced with the weight on the table
  bool jam_geometry = false;  // μ_t·h > r at the leading support point
  bool jams = false;    // the leading edge's normal force runs away and the grasp gives
  bool stable() const { return holds && !jams; }
};
SlideStatics SlideStaticsAt(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                            const StaticsParams& params, const Wrench& weight, const TableContact& table);

// The support points within 1 mm of the farthest reach ahead of the pivot along the slide, that
// reach r and the pivot's height h above them (the jam geometry μ_t·h > r).
struct LeadingEdge {
  std::vector<Eigen::Vector3d> points_G;
  double reach_m = 0, height_m = 0;
};
LeadingEdge LeadingEdgeOf(const Eigen::Vector3d& pivot_G, const TableContact& table);

// The table friction μ* ∈ [0, mu_max] at which a slide stops being stable (bisection to
// `tolerance`, mu_max when it holds throughout, 0 when it fails at once).
double CriticalTableFriction(const ContactSet& contacts, const Eigen::Vector3d& pivot_G,
                             const StaticsParams& params, const Wrench& weight, TableContact table,
                             double mu_max = 2.0, double tolerance = 0.005);

// The weight's wrench on the object about the pivot, in G: m·g downwards at the CoM.
Wrench WeightWrench_G(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& p_WP,
                      const Eigen::Vector3d& p_WC, double mass_kg);

}  // namespace graspscore

// The analytic grasp proposer: antipodal contact pairs on the object's surface, several
// approach directions per pair, gripper boxes checked against the object and the table
// at the resting pose, scored by an antipodal quality and spread over the object.
//
// Method (per surface sample p1 with outward normal n1, drawn uniformly by area):
//  1. cast from p1 along −n1 through the object (possibly through several parts) to the
//     point p2 where it leaves; d = |p2 − p1|, u = (p2 − p1)/d;
//  2. keep the pair when d + clearance ≤ the gripper's opening and both contact normals
//     lie in the friction cone: angle(−n1, u) ≤ atan μ and angle(n2, u) ≤ atan μ;
//  3. G: +y = u (p1 under the −y pad, p2 under the +y pad), +x the approach, rotated about
//     y through rotations_per_pair evenly spaced angles (one random offset per pair)
//     starting from the direction closest to straight down in W; the contacts sit at
//     G = (x_c, ∓d/2, 0), on the pads' faces, with x_c = f · x_tip for f in
//     contact_offsets tried in order, the first collision-free one kept
//     (x_tip = pad_center_x + pad_length/2). The default starts at f = 0: G's origin at
//     the midpoint, the pads centred on the contacts; when the gripper collides there it
//     backs off along −x so that the contacts move towards the fingertips, which is what
//     lets it take an object lower than its fingers are long from the table;
//  4. a pose is kept only when the validator can execute it: the shared feasibility check
//     (analyzer/feasibility.h) with the validator's approach (fingers at the approach
//     opening d + clearance + 2 × approach.clearance_m, the grasp pose and the approach
//     path back along −x), every gripper box (palm and both fingers, GripperBoxesAt)
//     clear of every part and of the table top z = 0 at X_WO;
//  5. deduplicate: best score first, a pose is dropped when a kept one lies within
//     dedup_position_m and dedup_angle_rad of it (ClusterGrasps' leaders; the π-turn
//     about x that swaps the fingers counts as the same orientation), then
//     pick `count` by farthest-point selection in the metric
//     |Δp| / coverage_position_scale_m + Δangle / coverage_angle_scale_rad, starting from
//     the best score, so that the picks spread over the whole object.
//
// Score (unitless, in [0, 1], higher is better; the CoM plays no part):
//   score = (w_a · q_align + w_s · q_support + w_c · q_centre) / (w_a + w_s + w_c), where
//   q_align   = 1 − max(angle(−n1, u), angle(n2, u)) / atan μ: the unused share of the
//               friction cone at the worse contact (1: normals along the closing line);
//   q_support = the share of a 5 × 3 grid over both pad faces (90% of the pad's length
//               and height) under which the object's surface lies within
//               clearance/2 + pad_support_depth_m of the pad, cast along the closing
//               axis: low near the object's edges and on thin or strongly curved parts;
//   q_centre  = 1 − |x_c − pad_center_x| / (pad_length/2): 1 with the contacts at the
//               pads' centre, 0 at their edge.
// Output is ordered by score (ties: the order they were found) with ids g0001, g0002, ...
// Everything is deterministic for a seed (one std::mt19937_64, no threads).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "analyzer/feasibility.h"
#include "analyzer/grasp.h"
#include "analyzer/gripper.h"
#include "analyzer/object.h"

namespace graspscore {

struct ProposerParams {
  int count = 100;                         // grasps wanted [-]
  std::uint64_t seed = 1;                  // seeds the one std::mt19937_64 [-]
  double friction = 0.5;                   // pad–object μ; cone half-angle atan μ [-]
  int rotations_per_pair = 8;              // approach directions about the closing axis [-]
  double rotation_jitter = 1.0;            // random offset of those angles, share of a step [-]
  int max_surface_samples = 20000;         // surface points drawn at most (attempts) [-]
  int pool_factor = 8;                     // stop once pool_factor × count poses passed [-]
  double clearance_m = 0.002;              // opening beyond the contact distance [m]
  double min_width_m = 0.001;              // thinner contact pairs are ignored [m]
  ApproachParams approach;                 // the validator's approach, checked for collisions
  double outer_surface_depth_m = 1e-6;     // a sample this deep in another part is inside [m]
  double dedup_position_m = 0.005;         // duplicates: centres this close [m] (0: off) ...
  double dedup_angle_rad = 0.2;            // ... and orientations this close [rad]
  double coverage_position_scale_m = 0.01; // farthest-point metric: length unit [m]
  double coverage_angle_scale_rad = 0.5;   // farthest-point metric: angle unit [rad]
  double pad_support_depth_m = 0.003;      // surface within this of the contact plane [m]
  std::vector<double> contact_offsets{0.0, 0.5, 0.75, 0.9, 0.95};  // f, tried in order [-]
  double weight_alignment = 0.4;           // w_a in the score [-]
  double weight_support = 0.4;             // w_s in the score [-]
  double weight_centring = 0.2;            // w_c in the score [-]
};

// One proposed grasp with the contacts it was built from (all in O).
struct GraspCandidate {
  Grasp grasp;
  Eigen::Vector3d contact_minus_O = Eigen::Vector3d::Zero();  // p1, under the −y pad [m]
  Eigen::Vector3d contact_plus_O = Eigen::Vector3d::Zero();   // p2, under the +y pad [m]
  Eigen::Vector3d normal_minus_O = Eigen::Vector3d::Zero();   // outward normal at p1
  Eigen::Vector3d normal_plus_O = Eigen::Vector3d::Zero();    // outward normal at p2
  int part_minus = -1;                                        // part p1 lies on
  int part_plus = -1;                                         // part p2 lies on
  double alignment_quality = 0.0;                             // q_align [0, 1]
  double support_quality = 0.0;                               // q_support [0, 1]
  double centring_quality = 0.0;                              // q_centre [0, 1]
  double contact_x_m = 0.0;                                   // x_c: contacts' x in G [m]
};

// Where the attempts went (counts of surface samples, then of poses).
struct ProposalStats {
  int surface_samples = 0;       // points drawn
  int inner_samples = 0;         // inside another part (not on the object's surface)
  int no_exit = 0;               // the ray along −n found no way through (numerics)
  int too_thin = 0;              // d < min_width_m
  int too_wide = 0;              // d + clearance > max opening
  double narrowest_too_wide_m = 0.0;  // smallest d among the too wide (0 if none) [m]
  int outside_cone = 0;          // a normal outside the friction cone
  int pairs = 0;                 // antipodal pairs that fit the opening
  int poses = 0;                 // poses tried (pairs × rotations)
  int table_collisions = 0;      // rejected poses: at the last offset in the table (grasp or approach)
  int object_collisions = 0;     // rejected poses: at the last offset in the object (grasp or approach)
  int collision_free = 0;        // poses that passed
  int distinct = 0;              // collision-free poses left after deduplication
};

struct Proposal {
  std::vector<GraspCandidate> candidates;  // at most params.count, best score first
  ProposalStats stats;
};

// Proposes grasps on the object at its resting pose object.X_WO. Throws InputError for
// parameters out of range.
Proposal ProposeGrasps(const ObjectModel& object, const GripperSpec& gripper,
                       const ProposerParams& params);

// The grasps of a proposal, in order.
std::vector<Grasp> ProposalGrasps(const Proposal& proposal);

// A sentence on why a proposal has fewer grasps than asked (empty when it has enough).
std::string ShortfallMessage(const Proposal& proposal, const ProposerParams& params,
                             const GripperSpec& gripper);

}  // namespace graspscore

#include "analyzer/proposer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "analyzer/analysis.h"
#include "analyzer/error.h"
#include "analyzer/feasibility.h"
#include "analyzer/geometry.h"
#include "analyzer/json_util.h"

namespace graspscore {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSampleBatch = 256;  // surface points drawn at a time

void CheckParams(const ProposerParams& p) {
  const std::string where = "proposer parameters";
  auto require = [&](bool ok, const std::string& field, const std::string& what, double value) {
    if (!ok || !std::isfinite(value))
      ThrowInput(where, field, what + ", got " + FormatNumber(value));
  };
  require(p.count >= 0, "count", "must be ≥ 0", p.count);
  require(p.friction > 0, "friction", "must be > 0", p.friction);
  require(p.rotations_per_pair >= 1, "rotations_per_pair", "must be ≥ 1", p.rotations_per_pair);
  require(p.rotation_jitter >= 0 && p.rotation_jitter <= 1, "rotation_jitter",
          "must be in [0, 1]", p.rotation_jitter);
  require(p.max_surface_samples >= 0, "max_surface_samples", "must be ≥ 0",
          p.max_surface_samples);
  require(p.pool_factor >= 1, "pool_factor", "must be ≥ 1", p.pool_factor);
  require(p.clearance_m >= 0, "clearance_m", "must be ≥ 0", p.clearance_m);
  require(p.min_width_m >= 0, "min_width_m", "must be ≥ 0", p.min_width_m);
  require(p.approach.penetration_m >= 0, "approach.penetration_m", "must be ≥ 0",
          p.approach.penetration_m);
  require(p.approach.clearance_m >= 0, "approach.clearance_m", "must be ≥ 0", p.approach.clearance_m);
  require(p.approach.distance_m >= 0, "approach.distance_m", "must be ≥ 0", p.approach.distance_m);
  require(p.approach.checks >= 0, "approach.checks", "must be ≥ 0", p.approach.checks);
  require(p.outer_surface_depth_m >= 0, "outer_surface_depth_m", "must be ≥ 0",
          p.outer_surface_depth_m);
  require(p.dedup_position_m >= 0, "dedup_position_m", "must be ≥ 0", p.dedup_position_m);
  require(p.dedup_angle_rad >= 0, "dedup_angle_rad", "must be ≥ 0", p.dedup_angle_rad);
  require(p.coverage_position_scale_m > 0, "coverage_position_scale_m", "must be > 0",
          p.coverage_position_scale_m);
  require(p.coverage_angle_scale_rad > 0, "coverage_angle_scale_rad", "must be > 0",
          p.coverage_angle_scale_rad);
  require(p.pad_support_depth_m >= 0, "pad_support_depth_m", "must be ≥ 0",
          p.pad_support_depth_m);
  require(p.weight_alignment >= 0, "weight_alignment", "must be ≥ 0", p.weight_alignment);
  require(p.weight_support >= 0, "weight_support", "must be ≥ 0", p.weight_support);
  require(p.weight_centring >= 0, "weight_centring", "must be ≥ 0", p.weight_centring);
  const double sum = p.weight_alignment + p.weight_support + p.weight_centring;
  require(sum > 0, "weight_alignment + weight_support + weight_centring", "must be > 0", sum);
  require(!p.contact_offsets.empty(), "contact_offsets", "must not be empty", 0.0);
  for (size_t i = 0; i < p.contact_offsets.size(); ++i)
    require(p.contact_offsets[i] >= 0 && p.contact_offsets[i] <= 1,
            ("contact_offsets[" + std::to_string(i) + "]").c_str(), "must be in [0, 1]",
            p.contact_offsets[i]);
}

// Angle [rad] between two unit vectors, accurate near 0 and π.
double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The unit vector perpendicular to unit y closest to `preferred` (else to a frame axis).
Eigen::Vector3d PerpendicularTowards(const Eigen::Vector3d& y, const Eigen::Vector3d& preferred) {
  Eigen::Vector3d a = preferred - preferred.dot(y) * y;
  if (a.norm() > 1e-6) return a.normalized();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i);
    a = e - e.dot(y) * y;
    if (a.norm() > 0.5) return a.normalized();
  }
  return Eigen::Vector3d::UnitX();  // unreachable for a unit y
}

// q_support: share of a 5 × 3 grid over both pad faces with the object's surface within
// `reach` of the pad face along the closing axis.
double PadSupport(const ObjectModel& object, const std::vector<PartBound>& bounds,
                  const GripperSpec& gripper, const Pose& X_OG, double width_m, double reach_m) {
  constexpr std::array<double, 5> kAlong{-0.45, -0.225, 0.0, 0.225, 0.45};
  constexpr std::array<double, 3> kAcross{-0.45, 0.0, 0.45};
  int supported = 0, total = 0;
  for (const double side : {-1.0, 1.0}) {
    const Eigen::Vector3d d_O = X_OG.linear() * Eigen::Vector3d(0, -side, 0);
    for (const double sx : kAlong)
      for (const double sz : kAcross) {
        const Eigen::Vector3d o_G(gripper.pad_center_x_m + sx * gripper.pad_length_m,
                                  side * 0.5 * width_m, sz * gripper.pad_height_m);
        supported += RayCast(object, X_OG * o_G, d_O, reach_m, &bounds).has_value();
        ++total;
      }
  }
  return static_cast<double>(supported) / total;
}

// Indices of `sorted` (best first) that survive deduplication: the leaders of greedy
// clustering in that order.
std::vector<int> Deduplicate(const std::vector<GraspCandidate>& sorted, double dpos,
                             double dang) {
  std::vector<int> kept;
  if (dpos <= 0) {
    for (size_t i = 0; i < sorted.size(); ++i) kept.push_back(static_cast<int>(i));
    return kept;
  }
  std::vector<Grasp> grasps;
  grasps.reserve(sorted.size());
  for (const GraspCandidate& c : sorted) grasps.push_back(c.grasp);
  const std::vector<int> cluster = ClusterGrasps(grasps, {dpos, dang});
  int clusters = 0;
  for (size_t i = 0; i < cluster.size(); ++i)
    if (cluster[i] == clusters) {
      kept.push_back(static_cast<int>(i));
      ++clusters;
    }
  return kept;
}

// Farthest-point selection of `count` of `items` (indices into sorted), starting at the
// first (best score); ties go to the earlier (better) item. Returns selection order.
std::vector<int> FarthestPoints(const std::vector<GraspCandidate>& sorted,
                                std::vector<int> items, int count,
                                const ProposerParams& params) {
  if (static_cast<int>(items.size()) <= count) return items;
  auto distance = [&](int a, int b) {
    const Pose& X = sorted[a].grasp.X_OG;
    const Pose& Y = sorted[b].grasp.X_OG;
    return (X.translation() - Y.translation()).norm() / params.coverage_position_scale_m +
           GraspAngleDistance(X.linear(), Y.linear()) / params.coverage_angle_scale_rad;
  };
  std::vector<int> chosen;
  chosen.reserve(count);
  chosen.push_back(items[0]);
  std::vector<double> nearest(items.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> taken(items.size(), false);
  taken[0] = true;
  size_t last = 0;
  while (static_cast<int>(chosen.size()) < count) {
    size_t best = items.size();
    double best_d = -1.0;
    for (size_t i = 0; i < items.size(); ++i) {
      if (taken[i]) continue;
      nearest[i] = std::min(nearest[i], distance(items[i], items[last]));
      if (nearest[i] > best_d) {
        best_d = nearest[i];
        best = i;
      }
    }
    taken[best] = true;
    chosen.push_back(items[best]);
    last = best;
  }
  return chosen;
}

// A length or coefficient for messages, 4 significant digits.
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

std::string GraspId(size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "g%04zu", index + 1);
  return buf;
}

// A proposal's inputs and what follows from them for every sample.
struct Setting {
  const ObjectModel& object;
  const GripperSpec& gripper;
  const ProposerParams& params;
  const std::vector<PartBound> bounds;
  const double cone_rad;         // friction cone half-angle atan μ [rad]
  const Eigen::Vector3d down_O;  // straight down in W, in O
  const double step_rad;         // between a pair's approach directions [rad]
  const double weight_sum;       // w_a + w_s + w_c
  const double x_tip;            // the pads' tips along x in G [m]

  Setting(const ObjectModel& o, const GripperSpec& g, const ProposerParams& p)
      : object(o),
        gripper(g),
        params(p),
        bounds(PartBounds(o)),
        cone_rad(std::atan(p.friction)),
        down_O(o.X_WO.linear().transpose() * -Eigen::Vector3d::UnitZ()),
        step_rad(2 * kPi / p.rotations_per_pair),
        weight_sum(p.weight_alignment + p.weight_support + p.weight_centring),
        x_tip(g.pad_center_x_m + 0.5 * g.pad_length_m) {}
};

// An antipodal contact pair: a surface sample and where the ray along its inward normal leaves
// the object.
struct AntipodalPair {
  SurfacePoint minus;    // under the −y pad
  RayHit plus;           // under the +y pad
  Eigen::Vector3d u;     // the closing axis, G's +y, in O
  double width_m = 0;    // the contacts' distance plus the clearance [m]
  double worst_rad = 0;  // the larger angle of the two normals to the closing axis [rad]
};

// The pair from surface sample `sp`, or none where it is inside, too thin, too wide or outside
// the friction cone (each counted in `st`).
std::optional<AntipodalPair> PairAt(const Setting& s, const SurfacePoint& sp,
                                    ProposalStats& st) {
  const ProposerParams& params = s.params;
  if (!OnOuterSurface(s.object, sp, params.outer_surface_depth_m, &s.bounds)) {
    ++st.inner_samples;
    return std::nullopt;
  }
  const Eigen::Vector3d u = -sp.n_O;
  const std::optional<RayHit> exit = RayExit(s.object, sp.p_O, u, 1e-6, &s.bounds);
  if (!exit) {
    ++st.no_exit;
    return std::nullopt;
  }
  const double d = exit->t;
  if (d < params.min_width_m) {
    ++st.too_thin;
    return std::nullopt;
  }
  const double width = d + params.clearance_m;
  if (width > s.gripper.max_opening_m) {
    if (st.too_wide == 0 || d < st.narrowest_too_wide_m) st.narrowest_too_wide_m = d;
    ++st.too_wide;
    return std::nullopt;
  }
  const double worst_rad = std::max(Angle(-sp.n_O, u), Angle(exit->n_O, u));
  if (worst_rad > s.cone_rad) {
    ++st.outside_cone;
    return std::nullopt;
  }
  ++st.pairs;
  return AntipodalPair{sp, *exit, u, width, worst_rad};
}

// The candidate of `pair` at the collision-free pose X_OG, its contacts x_c along x in G,
// with its qualities and score.
GraspCandidate Candidate(const Setting& s, const AntipodalPair& pair, const Pose& X_OG,
                         double x_c) {
  const ProposerParams& params = s.params;
  const GripperSpec& gripper = s.gripper;
  GraspCandidate c;
  c.grasp.X_OG = X_OG;
  c.grasp.width_m = pair.width_m;
  c.contact_minus_O = pair.minus.p_O;
  c.contact_plus_O = pair.plus.p_O;
  c.normal_minus_O = pair.minus.n_O;
  c.normal_plus_O = pair.plus.n_O;
  c.part_minus = pair.minus.part;
  c.part_plus = pair.plus.part;
  c.contact_x_m = x_c;
  c.alignment_quality = 1.0 - pair.worst_rad / s.cone_rad;
  c.support_quality = PadSupport(s.object, s.bounds, gripper, X_OG, pair.width_m,
                                 0.5 * params.clearance_m + params.pad_support_depth_m);
  c.centring_quality = std::max(
      0.0, 1.0 - std::abs(x_c - gripper.pad_center_x_m) / (0.5 * gripper.pad_length_m));
  c.grasp.score = (params.weight_alignment * c.alignment_quality +
                   params.weight_support * c.support_quality +
                   params.weight_centring * c.centring_quality) /
                  s.weight_sum;
  return c;
}

// The poses of `pair`: rotations_per_pair approach directions about the closing axis, each at
// the first collision-free contact offset; adds their candidates to `pool`.
void AddPoses(const Setting& s, const AntipodalPair& pair, std::mt19937_64& rng,
              ProposalStats& st, std::vector<GraspCandidate>& pool) {
  const ProposerParams& params = s.params;
  const Eigen::Vector3d midpoint = 0.5 * (pair.minus.p_O + pair.plus.p_O);
  const Eigen::Vector3d a = PerpendicularTowards(pair.u, s.down_O);
  const Eigen::Vector3d b = a.cross(pair.u);
  const double offset = params.rotation_jitter * (Uniform01(rng) - 0.5);
  for (int k = 0; k < params.rotations_per_pair; ++k) {
    const double theta = (k + offset) * s.step_rad;
    const Eigen::Vector3d x = std::cos(theta) * a + std::sin(theta) * b;
    Pose X_OG = Pose::Identity();
    X_OG.linear().col(0) = x;
    X_OG.linear().col(1) = pair.u;
    X_OG.linear().col(2) = x.cross(pair.u);
    ++st.poses;
    Feasibility feasible;
    double x_c = 0.0;
    for (const double f : params.contact_offsets) {
      x_c = f * s.x_tip;
      X_OG.translation() = midpoint - x_c * x;
      feasible = CheckApproach(s.object, s.bounds, s.gripper, X_OG, pair.width_m, params.approach);
      if (feasible.feasible) break;
    }
    if (!feasible.feasible) {
      const bool table = feasible.collision == Collision::kGripperTable;
      ++(table ? st.table_collisions : st.object_collisions);
      continue;
    }
    ++st.collision_free;
    pool.push_back(Candidate(s, pair, X_OG, x_c));
  }
}

// Draws surface samples in batches until max_surface_samples or a pool of pool_factor × count
// candidates.
std::vector<GraspCandidate> SamplePool(const Setting& s, std::mt19937_64& rng, ProposalStats& st) {
  const ProposerParams& params = s.params;
  const long long pool_target = static_cast<long long>(params.count) * params.pool_factor;
  std::vector<GraspCandidate> pool;
  while (st.surface_samples < params.max_surface_samples &&
         static_cast<long long>(pool.size()) < pool_target) {
    const int n = std::min(kSampleBatch, params.max_surface_samples - st.surface_samples);
    const std::vector<SurfacePoint> points = SampleSurface(s.object, n, rng);
    for (const SurfacePoint& sp : points) {
      if (static_cast<long long>(pool.size()) >= pool_target) break;
      ++st.surface_samples;
      if (const std::optional<AntipodalPair> pair = PairAt(s, sp, st))
        AddPoses(s, *pair, rng, st, pool);
    }
  }
  return pool;
}

// Orders the pool by score, drops duplicates and picks `count` spread over the object, best
// score first, into out.candidates with their ids.
void PickCandidates(std::vector<GraspCandidate> pool, const ProposerParams& params,
                    Proposal& out) {
  std::stable_sort(pool.begin(), pool.end(), [](const GraspCandidate& l, const GraspCandidate& r) {
    return l.grasp.score > r.grasp.score;
  });
  std::vector<int> distinct = Deduplicate(pool, params.dedup_position_m, params.dedup_angle_rad);
  out.stats.distinct = static_cast<int>(distinct.size());
  std::vector<int> chosen = FarthestPoints(pool, std::move(distinct), params.count, params);
  // Best score first; the pool is sorted by score, so index order is score order.
  std::sort(chosen.begin(), chosen.end());
  out.candidates.reserve(chosen.size());
  for (const int i : chosen) {
    out.candidates.push_back(pool[i]);
    out.candidates.back().grasp.id = GraspId(out.candidates.size() - 1);
  }
}

}  // namespace

Proposal ProposeGrasps(const ObjectModel& object, const GripperSpec& gripper,
                       const ProposerParams& params) {
  CheckParams(params);
  Proposal out;
  if (params.count == 0 || object.parts.empty()) return out;
  std::mt19937_64 rng(params.seed);
  const Setting setting(object, gripper, params);
  PickCandidates(SamplePool(setting, rng, out.stats), params, out);
  return out;
}

std::vector<Grasp> ProposalGrasps(const Proposal& proposal) {
  std::vector<Grasp> grasps;
  grasps.reserve(proposal.candidates.size());
  for (const GraspCandidate& c : proposal.candidates) grasps.push_back(c.grasp);
  return grasps;
}

std::string ShortfallMessage(const Proposal& proposal, const ProposerParams& params,
                             const GripperSpec& gripper) {
  const ProposalStats& st = proposal.stats;
  const int found = static_cast<int>(proposal.candidates.size());
  if (found >= params.count) return "";
  std::ostringstream s;
  s << "found " << found << " of the " << params.count << " grasps asked for after "
    << st.surface_samples << " surface samples";
  if (st.pairs == 0 && st.too_wide > 0) {
    s << ": no pair of opposite surface points fits the " << gripper.name << " gripper's "
      << Short(gripper.max_opening_m) << " m opening (the narrowest found is "
      << Short(st.narrowest_too_wide_m) << " m, plus " << Short(params.clearance_m)
      << " m clearance); the object is too wide for this gripper";
    return s.str();
  }
  s << " (" << st.too_wide << " wider than the " << Short(gripper.max_opening_m)
    << " m opening, " << st.outside_cone << " outside the friction cone of mu = "
    << Short(params.friction) << ", " << st.pairs << " antipodal pairs; of their "
    << st.poses << " poses " << st.table_collisions << " reach below the table, "
    << st.object_collisions << " collide with the object (at the grasp or along the approach), "
    << (st.collision_free - st.distinct) << " duplicate others)";
  return s.str();
}

}  // namespace graspscore

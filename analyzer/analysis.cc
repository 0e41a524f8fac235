#include "analyzer/analysis.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "analyzer/error.h"
#include "analyzer/json_util.h"

namespace graspscore {

double GraspAngleDistance(const Eigen::Matrix3d& R_OA, const Eigen::Matrix3d& R_OB) {
  const Eigen::Matrix3d flip = Eigen::Vector3d(1, -1, -1).asDiagonal();  // Rx(π)
  return std::min(RotationAngle(R_OA, R_OB), RotationAngle(R_OA, R_OB * flip));
}

namespace {

// GraspAngleDistance(R_OA, R_OB) ≤ a, decided from traces: trace(R_OAᵀ R_OB) = Σ col dots,
// and the finger-swapped R_OB·Rx(π) negates the y and z column dots.
bool WithinAngle(const Eigen::Matrix3d& R_OA, const Eigen::Matrix3d& R_OB, double min_trace) {
  const double dx = R_OA.col(0).dot(R_OB.col(0));
  const double dyz = R_OA.col(1).dot(R_OB.col(1)) + R_OA.col(2).dot(R_OB.col(2));
  return dx + dyz >= min_trace || dx - dyz >= min_trace;
}

}  // namespace

std::vector<int> ClusterGrasps(const std::vector<Grasp>& grasps, const ClusteringParams& params) {
  // Leaders are hashed into a grid of cells one position threshold wide, so that a grasp
  // only looks at leaders in the 27 cells around it; it joins the lowest-numbered cluster
  // among the leaders within both thresholds (the same result as scanning all leaders).
  const double cell = params.position_threshold_m;
  const double r2 = cell * cell;
  // angle(R) ≤ a  ⟺  trace(R) ≥ 1 + 2 cos a.
  const double min_trace = 1.0 + 2.0 * std::cos(params.angle_threshold_rad);
  auto key = [](long long x, long long y, long long z) {
    return (x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL);
  };
  std::unordered_map<long long, std::vector<int>> grid;
  std::vector<size_t> leaders;
  std::vector<int> cluster(grasps.size(), -1);
  for (size_t i = 0; i < grasps.size(); ++i) {
    const Eigen::Vector3d p = grasps[i].X_OG.translation();
    const long long cx = static_cast<long long>(std::floor(p.x() / cell));
    const long long cy = static_cast<long long>(std::floor(p.y() / cell));
    const long long cz = static_cast<long long>(std::floor(p.z() / cell));
    int best = -1;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (int c : it->second) {
            if (best >= 0 && c >= best) continue;
            const Grasp& leader = grasps[leaders[static_cast<size_t>(c)]];
            if ((p - leader.X_OG.translation()).squaredNorm() <= r2 &&
                WithinAngle(leader.X_OG.linear(), grasps[i].X_OG.linear(), min_trace))
              best = c;
          }
        }
    if (best < 0) {
      best = static_cast<int>(leaders.size());
      leaders.push_back(i);
      grid[key(cx, cy, cz)].push_back(best);
    }
    cluster[i] = best;
  }
  return cluster;
}

namespace {

// Ranks cluster representatives by margin(g); writes rank and recommended via the setters.
template <typename MarginOf, typename SetRank>
void RankBy(std::vector<GraspAnalysis>& grasps, int num_clusters, const RankingParams& ranking,
            MarginOf margin_of, SetRank set_rank) {
  std::vector<int> best(static_cast<size_t>(num_clusters), -1);
  for (size_t i = 0; i < grasps.size(); ++i) {
    int& b = best[static_cast<size_t>(grasps[i].cluster)];
    if (b < 0 || margin_of(grasps[i]) < margin_of(grasps[static_cast<size_t>(b)]))
      b = static_cast<int>(i);
  }
  std::stable_sort(best.begin(), best.end(), [&](int a, int b) {
    return margin_of(grasps[static_cast<size_t>(a)]) < margin_of(grasps[static_cast<size_t>(b)]);
  });
  for (size_t r = 0; r < best.size(); ++r) {
    GraspAnalysis& g = grasps[static_cast<size_t>(best[r])];
    const bool recommended = static_cast<int>(r) < ranking.recommended_count &&
                             margin_of(g) <= ranking.margin_threshold;
    set_rank(g, static_cast<int>(r) + 1, recommended);
  }
}

}  // namespace

void RankAndRecommend(std::vector<GraspAnalysis>& grasps, const GripperSpec& gripper) {
  std::vector<Grasp> plain;
  plain.reserve(grasps.size());
  for (const auto& g : grasps) plain.push_back(g.grasp);
  const std::vector<int> cluster = ClusterGrasps(plain, gripper.clustering);
  int num_clusters = 0;
  for (size_t i = 0; i < grasps.size(); ++i) {
    grasps[i].cluster = cluster[i];
    grasps[i].rank_lift = grasps[i].rank_slide = 0;
    grasps[i].recommended_lift = grasps[i].recommended_slide = false;
    num_clusters = std::max(num_clusters, cluster[i] + 1);
  }
  RankBy(grasps, num_clusters, gripper.ranking,
         [](const GraspAnalysis& g) { return g.lift.margin; },
         [](GraspAnalysis& g, int rank, bool rec) {
           g.rank_lift = rank;
           g.recommended_lift = rec;
         });
  RankBy(grasps, num_clusters, gripper.ranking,
         [](const GraspAnalysis& g) { return g.slide.margin; },
         [](GraspAnalysis& g, int rank, bool rec) {
           g.rank_slide = rank;
           g.recommended_slide = rec;
         });
}

Analysis AnalyzeGrasps(const ObjectModel& object, const GripperSpec& gripper,
                       const std::vector<Grasp>& grasps, const AnalysisOptions& options) {
  Analysis a;
  a.object_name = object.name;
  a.mass_kg = object.props_O.mass_kg;
  a.com_O = object.props_O.com_m;
  a.X_WO = object.X_WO;
  a.gripper = gripper;
  a.options = options;
  const TorqueScene scene = SceneOf(a);
  a.grasps.resize(grasps.size());
  for (size_t i = 0; i < grasps.size(); ++i) {
    GraspAnalysis& g = a.grasps[i];
    g.grasp = grasps[i];
    g.lift = AnalyzeLift(scene, g.grasp.X_OG);
    g.slide = AnalyzeSlide(scene, g.grasp.X_OG,
                           options.per_direction ? &g.slide_per_direction_tau_G : nullptr);
  }
  RankAndRecommend(a.grasps, gripper);
  return a;
}

TorqueScene SceneOf(const Analysis& a) {
  TorqueScene s;
  s.X_WO = a.X_WO;
  s.p_OC = a.com_O;
  s.mass_kg = a.mass_kg;
  s.table_friction = a.options.table_friction;
  s.tau_max_Nm = a.gripper.tau_max_Nm;
  s.slide_directions = a.options.slide_directions;
  return s;
}

nlohmann::json AnalysisToJson(const Analysis& a) {
  const double deg_per_step = 360.0 / a.options.slide_directions;
  nlohmann::json grasps = nlohmann::json::array();
  for (const GraspAnalysis& g : a.grasps) {
    nlohmann::json slide = {{"tau_G", Vec3ToJson(g.slide.tau_G)},
                            {"worst_direction_deg", g.slide.worst_direction * deg_per_step},
                            {"margin", g.slide.margin},
                            {"stable", g.slide.stable}};
    if (!g.slide_per_direction_tau_G.empty()) {
      nlohmann::json per = nlohmann::json::array();
      for (size_t k = 0; k < g.slide_per_direction_tau_G.size(); ++k)
        per.push_back({{"direction_deg", static_cast<double>(k) * deg_per_step},
                       {"tau_G", Vec3ToJson(g.slide_per_direction_tau_G[k])}});
      slide["per_direction"] = std::move(per);
    }
    grasps.push_back({{"id", g.grasp.id},
                      {"X_OG", PoseToJson(g.grasp.X_OG)},
                      {"width", g.grasp.width_m},
                      {"score", g.grasp.score},
                      {"lift",
                       {{"tau_G", Vec3ToJson(g.lift.tau_G)},
                        {"margin", g.lift.margin},
                        {"stable", g.lift.stable}}},
                      {"slide", std::move(slide)},
                      {"cluster", g.cluster},
                      {"rank", {{"lift", g.rank_lift}, {"slide", g.rank_slide}}},
                      {"recommended_lift", g.recommended_lift},
                      {"recommended_slide", g.recommended_slide}});
  }
  const GripperSpec& gs = a.gripper;
  return {{"schema", "graspscore.analysis/1"},
          {"object",
           {{"name", a.object_name},
            {"mass", a.mass_kg},
            {"com_O", Vec3ToJson(a.com_O)},
            {"X_WO", PoseToJson(a.X_WO)}}},
          {"gripper",
           {{"name", gs.name},
            {"tau_max", Vec3ToJson(gs.tau_max_Nm)},
            {"tau_max_source", gs.tau_max_source},
            {"max_opening_m", gs.max_opening_m},
            {"grip_force_N", gs.grip_force_N},
            {"clustering",
             {{"position_threshold_m", gs.clustering.position_threshold_m},
              {"angle_threshold_rad", gs.clustering.angle_threshold_rad}}},
            {"ranking",
             {{"margin_threshold", gs.ranking.margin_threshold},
              {"recommended_count", gs.ranking.recommended_count}}}}},
          {"table_friction", a.options.table_friction},
          {"slide_directions", a.options.slide_directions},
          {"gravity", kGravity},
          {"grasps", std::move(grasps)}};
}

Analysis ReadAnalysis(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  CheckSchema(j, "graspscore.analysis/1", path);
  Analysis a;
  const auto& obj = Require(j, "object", path, "");
  a.object_name = obj.value("name", "");
  a.mass_kg = PositiveNumber(obj, "mass", path + ": object", 0.0);
  a.com_O = Vec3FromJson(Require(obj, "com_O", path, "object"), path, "object.com_O");
  a.X_WO = PoseFromJson(Require(obj, "X_WO", path, "object"), path, "object.X_WO");
  const auto& gr = Require(j, "gripper", path, "");
  a.gripper.name = gr.value("name", a.gripper.name);
  a.gripper.tau_max_Nm = Vec3FromJson(Require(gr, "tau_max", path, "gripper"), path,
                                      "gripper.tau_max");
  a.gripper.tau_max_source = gr.value("tau_max_source", a.gripper.tau_max_source);
  a.gripper.max_opening_m = PositiveNumber(gr, "max_opening_m", path + ": gripper",
                                           a.gripper.max_opening_m);
  a.gripper.grip_force_N = PositiveNumber(gr, "grip_force_N", path + ": gripper",
                                          a.gripper.grip_force_N);
  if (gr.contains("clustering")) {
    a.gripper.clustering.position_threshold_m = PositiveNumber(
        gr["clustering"], "position_threshold_m", path + ": gripper.clustering",
        a.gripper.clustering.position_threshold_m);
    a.gripper.clustering.angle_threshold_rad = PositiveNumber(
        gr["clustering"], "angle_threshold_rad", path + ": gripper.clustering",
        a.gripper.clustering.angle_threshold_rad);
  }
  if (gr.contains("ranking")) {
    a.gripper.ranking.margin_threshold = PositiveNumber(
        gr["ranking"], "margin_threshold", path + ": gripper.ranking",
        a.gripper.ranking.margin_threshold);
    a.gripper.ranking.recommended_count = static_cast<int>(PositiveNumber(
        gr["ranking"], "recommended_count", path + ": gripper.ranking",
        a.gripper.ranking.recommended_count));
  }
  a.options.table_friction = PositiveNumber(j, "table_friction", path, 0.5);
  a.options.slide_directions = static_cast<int>(PositiveNumber(j, "slide_directions", path, 16));
  const auto& arr = Require(j, "grasps", path, "");
  if (!arr.is_array()) ThrowInput(path, "grasps", "expected an array");
  const TorqueScene scene = SceneOf(a);
  for (size_t i = 0; i < arr.size(); ++i) {
    const std::string prefix = "grasps[" + std::to_string(i) + "]";
    const auto& e = arr[i];
    GraspAnalysis g;
    const auto& id = Require(e, "id", path, prefix);
    g.grasp.id = id.is_string() ? id.get<std::string>() : id.dump();
    g.grasp.X_OG = PoseFromJson(Require(e, "X_OG", path, prefix), path, prefix + ".X_OG");
    g.grasp.width_m = Number(e, "width", path + ": " + prefix, 0.0);
    g.grasp.score = Number(e, "score", path + ": " + prefix, 0.0);
    CheckGrasp(g.grasp, &a.gripper, path, prefix);
    // Torques are recomputed from the file's own scene so that they are always consistent.
    g.lift = AnalyzeLift(scene, g.grasp.X_OG);
    g.slide = AnalyzeSlide(scene, g.grasp.X_OG);
    g.cluster = e.value("cluster", -1);
    if (e.contains("rank")) {
      g.rank_lift = e["rank"].value("lift", 0);
      g.rank_slide = e["rank"].value("slide", 0);
    }
    g.recommended_lift = e.value("recommended_lift", false);
    g.recommended_slide = e.value("recommended_slide", false);
    a.grasps.push_back(std::move(g));
  }
  return a;
}

}  // namespace graspscore

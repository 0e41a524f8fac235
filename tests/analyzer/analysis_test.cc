#include "analyzer/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "analyzer/error.h"
#include "analyzer/json_util.h"
#include "tests/analyzer/bar_test_util.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

using testing::MakePose;
using testing::RandomPose;
constexpr double kPi = std::numbers::pi;

// A 1 kg object whose CoM is at the origin of O, resting 0.02 m above the table.
ObjectModel PointObject() {
  ObjectModel o;
  o.name = "point";
  o.props_O.mass_kg = 1.0;
  o.props_O.com_m = Eigen::Vector3d::Zero();
  o.X_WO = MakePose(Eigen::Vector3d::UnitZ(), 0.3, {0.1, 0.2, 0.02});
  return o;
}

GripperSpec Spec() {
  GripperSpec s;
  s.params.tau_max_Nm = Eigen::Vector3d(0.5, 0.2, 1.0);
  s.clustering.position_threshold_m = 0.02;
  s.clustering.angle_threshold_rad = 0.3;
  s.ranking.margin_threshold = 1.0;
  s.ranking.recommended_count = 2;
  return s;
}

Grasp At(const std::string& id, const Pose& X_OG) { return Grasp{id, X_OG, 0.04, 0.0, std::nullopt}; }

// A 1 kg bar, 0.40 × 0.03 × 0.03 m along x with its CoM at O, resting on the table.
ObjectModel Bar() { return testing::Bar(0.40); }

// From above, closing across the bar along y, `x_m` along it from its CoM.
Grasp FromAbove(const std::string& id, double x_m) {
  Pose X = Pose::Identity();
  X.linear().col(0) = -Eigen::Vector3d::UnitZ();  // approach down
  X.linear().col(1) = Eigen::Vector3d::UnitY();   // closing across the bar
  X.linear().col(2) = X.linear().col(0).cross(X.linear().col(1));
  X.translation() = Eigen::Vector3d(x_m, 0, 0);
  return At(id, X);
}

TEST(GraspAngleDistance, TreatsFingerSwapAsTheSameGrasp) {
  const Eigen::Matrix3d R = MakePose({1, 2, 3}, 0.7, {0, 0, 0}).linear();
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(GraspAngleDistance(R, R * flip), 0.0, 1e-9);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(GraspAngleDistance(R, R * tilt), 0.4, 1e-9);
}

TEST(ClusterGrasps, GroupsNearbyPosesAndSeparatesFarOnes) {
  const ClusteringParams p = Spec().clustering;
  const Pose base = MakePose({0, 0, 1}, 0.0, {0, 0, 0});
  const std::vector<Grasp> grasps = {
      At("a", base),
      At("b", MakePose({0, 0, 1}, 0.1, {0.01, 0, 0})),   // near a
      At("c", MakePose({0, 0, 1}, 0.0, {0.10, 0, 0})),   // far in position
      At("d", MakePose({0, 0, 1}, 1.0, {0.0, 0.005, 0})), // near a, turned by 1 rad
      At("e", base * MakePose({1, 0, 0}, kPi, {0, 0, 0})),  // a with fingers swapped
  };
  const std::vector<int> c = ClusterGrasps(grasps, p);
  EXPECT_EQ(c[0], c[1]);
  EXPECT_NE(c[0], c[2]);
  EXPECT_NE(c[0], c[3]);
  EXPECT_EQ(c[0], c[4]);
}

TEST(AnalyzeGrasps, RanksClusterRepresentativesByMarginAndCapsRecommendations) {
  const ObjectModel obj = Bar();
  // Grasps across the bar, offset along it: the lift torque about the closing axis y grows with the offset.
  std::vector<Grasp> grasps;
  const double offsets[] = {0.15, 0.0, 0.05, 0.005, 0.10};
  for (int i = 0; i < 5; ++i) grasps.push_back(FromAbove("g" + std::to_string(i), -offsets[i]));
  const Analysis a = AnalyzeGrasps(obj, Spec(), grasps, AnalysisOptions{});
  // g1 (0) and g3 (0.005) share a cluster; g1 is its best member.
  EXPECT_EQ(a.grasps[1].cluster, a.grasps[3].cluster);
  EXPECT_EQ(a.grasps[1].rank_lift, 1);
  EXPECT_EQ(a.grasps[3].rank_lift, 0);  // not a representative
  EXPECT_EQ(a.grasps[2].rank_lift, 2);  // 0.05 m
  EXPECT_EQ(a.grasps[4].rank_lift, 3);  // 0.10 m
  EXPECT_EQ(a.grasps[0].rank_lift, 4);  // 0.15 m
  // recommended_count = 2 and margin ≤ 1: g1 and g2 only (g2: 0.05·9.81/0.2 = 2.45 > 1!)
  EXPECT_TRUE(a.grasps[1].recommended_lift);
  EXPECT_FALSE(a.grasps[2].recommended_lift);  // unstable by margin, though ranked 2nd
  EXPECT_FALSE(a.grasps[3].recommended_lift);
  EXPECT_NEAR(a.grasps[2].lift.margin, 0.05 * 9.81 / 0.2, 1e-12);
  EXPECT_FALSE(a.grasps[2].lift.stable);
  EXPECT_TRUE(a.grasps[1].lift.stable);
}

// A grasp whose pads meet nothing is never ranked nor recommended, however small its margin (its
// load is computed about G's origin, as if it held the object there).
TEST(AnalyzeGrasps, AGraspWhoseContactsWereNotFoundIsNeverRecommended) {
  const ObjectModel obj = Bar();
  Grasp above = FromAbove("above", 0.0);
  above.X_OG.translation().z() = 0.5;  // half a metre over the bar's CoM: nothing between the pads
  const Analysis a = AnalyzeGrasps(obj, Spec(), {above, FromAbove("held", 0.05)}, AnalysisOptions{});
  EXPECT_FALSE(a.grasps[0].contacts.found);
  EXPECT_LT(a.grasps[0].lift.margin, a.grasps[1].lift.margin);  // it would rank first
  EXPECT_EQ(a.grasps[0].rank_lift, 0);
  EXPECT_FALSE(a.grasps[0].recommended_lift);
  EXPECT_FALSE(a.grasps[0].recommended_slide);
  EXPECT_TRUE(a.grasps[1].contacts.found);
  EXPECT_EQ(a.grasps[1].rank_lift, 1);
}

TEST(AnalyzeGrasps, IsDeterministic) {
  std::mt19937_64 rng(21);
  std::vector<Grasp> grasps;
  for (int i = 0; i < 300; ++i) grasps.push_back(At(std::to_string(i), RandomPose(rng, 0.1)));
  const auto a = AnalysisToJson(AnalyzeGrasps(PointObject(), Spec(), grasps, AnalysisOptions{}));
  const auto b = AnalysisToJson(AnalyzeGrasps(PointObject(), Spec(), grasps, AnalysisOptions{}));
  EXPECT_EQ(a.dump(), b.dump());
}

// Independent re-computation from the file's own fields with plain arrays.
struct V3 { double x, y, z; };
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 RowTimes(const nlohmann::json& M, V3 v) {  // R_WGᵀ v: dot with the columns of M's 3×3
  V3 r;
  double* out[3] = {&r.x, &r.y, &r.z};
  for (int c = 0; c < 3; ++c)
    *out[c] = M[0][c].get<double>() * v.x + M[1][c].get<double>() * v.y + M[2][c].get<double>() * v.z;
  return r;
}
nlohmann::json Mul(const nlohmann::json& A, const nlohmann::json& B) {
  nlohmann::json C = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += A[r][k].get<double>() * B[k][c].get<double>();
      row.push_back(s);
    }
    C.push_back(row);
  }
  return C;
}

TEST(AnalysisFile, TorquesAndMarginsAgreeWithAnIndependentRecomputation) {
  std::mt19937_64 rng(33);
  ObjectModel obj = PointObject();
  obj.props_O.com_m = Eigen::Vector3d(0.03, -0.01, 0.02);
  obj.props_O.mass_kg = 0.37;
  std::vector<Grasp> grasps;
  for (int i = 0; i < 100; ++i) grasps.push_back(At(std::to_string(i), RandomPose(rng, 0.1)));
  AnalysisOptions opt;
  opt.table_friction = 0.45;
  opt.slide_directions = 12;
  const nlohmann::json j = AnalysisToJson(AnalyzeGrasps(obj, Spec(), grasps, opt));

  const double m = j["object"]["mass"], mu = j["table_friction"], g = j["gravity"];
  const int K = j["slide_directions"];
  const auto& X_WO = j["object"]["X_WO"];
  const auto& c = j["object"]["com_O"];
  V3 p_WC;
  double* pc[3] = {&p_WC.x, &p_WC.y, &p_WC.z};
  for (int r = 0; r < 3; ++r)
    *pc[r] = X_WO[r][0].get<double>() * c[0].get<double>() + X_WO[r][1].get<double>() * c[1].get<double>() +
             X_WO[r][2].get<double>() * c[2].get<double>() + X_WO[r][3].get<double>();
  const double tmax[3] = {j["gripper"]["tau_max"][0], j["gripper"]["tau_max"][1],
                          j["gripper"]["tau_max"][2]};
  auto margin = [&](V3 t) {
    return std::max({std::abs(t.x) / tmax[0], std::abs(t.y) / tmax[1], std::abs(t.z) / tmax[2]});
  };
  for (const auto& e : j["grasps"]) {
    const nlohmann::json X_WG = Mul(X_WO, e["X_OG"]);
    // The pivot: the contacts' midpoint, in G (G's origin here: the object has no parts).
    const auto& pv = e["pivot_G"];
    V3 p_WG;
    double* pg[3] = {&p_WG.x, &p_WG.y, &p_WG.z};
    for (int r = 0; r < 3; ++r)
      *pg[r] = X_WG[r][0].get<double>() * pv[0].get<double>() + X_WG[r][1].get<double>() * pv[1].get<double>() +
               X_WG[r][2].get<double>() * pv[2].get<double>() + X_WG[r][3].get<double>();
    const V3 lift = RowTimes(X_WG, Cross({p_WC.x - p_WG.x, p_WC.y - p_WG.y, p_WC.z - p_WG.z},
                                         {0, 0, -m * g}));
    EXPECT_NEAR(lift.x, e["lift"]["tau_G"][0].get<double>(), 1e-9);
    EXPECT_NEAR(lift.y, e["lift"]["tau_G"][1].get<double>(), 1e-9);
    EXPECT_NEAR(lift.z, e["lift"]["tau_G"][2].get<double>(), 1e-9);
    EXPECT_NEAR(margin(lift), e["lift"]["margin"].get<double>(), 1e-9);
    double worst = 0;
    for (int k = 0; k < K; ++k) {
      const double th = 2 * kPi * k / K;
      const V3 F{-mu * m * g * std::cos(th), -mu * m * g * std::sin(th), 0};
      worst = std::max(worst, margin(RowTimes(X_WG, Cross({p_WC.x - p_WG.x, p_WC.y - p_WG.y, -p_WG.z}, F))));
    }
    EXPECT_NEAR(worst, e["slide"]["margin"].get<double>(), 1e-9);
    EXPECT_EQ(worst <= 1.0, e["slide"]["stable"].get<bool>());
  }
}

TEST(AnalysisFile, NamesItsModelAndRefusesATableModelWithoutSupport) {
  const auto dir = testing::TempDir("analysis_model");
  AnalysisOptions opt;
  opt.model = TorqueModel::kTable;
  nlohmann::json j = AnalysisToJson(AnalyzeGrasps(PointObject(), Spec(), {At("g", Pose::Identity())}, opt));
  EXPECT_EQ(j["model"], "table");
  j["object"].erase("support");
  const std::string path = (dir / "a.json").string();
  WriteJsonFile(path, j);
  try {
    ReadAnalysis(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object.support"), std::string::npos) << e.what();
  }
}

TEST(AnalysisFile, RoundTripsThroughReadAnalysis) {
  const auto dir = testing::TempDir("analysis_roundtrip");
  std::mt19937_64 rng(2);
  std::vector<Grasp> grasps;
  for (int i = 0; i < 20; ++i) grasps.push_back(At("r" + std::to_string(i), RandomPose(rng, 0.1)));
  const Analysis a = AnalyzeGrasps(PointObject(), Spec(), grasps, AnalysisOptions{});
  const std::string path = (dir / "a.json").string();
  WriteJsonFile(path, AnalysisToJson(a));
  const Analysis b = ReadAnalysis(path);
  ASSERT_EQ(b.grasps.size(), a.grasps.size());
  EXPECT_EQ(AnalysisToJson(a).dump(), AnalysisToJson(b).dump());
}

// An analysis read back (calibrate, report) is checked like a new one: a wrong-typed field,
// an overflowing count or an absurd mass is an InputError naming the file, the field and the
// value, never a default, a JSON library error or a number cast out of range.
TEST(AnalysisFile, WrongTypesAndAbsurdValuesReadBackAreInputErrorsNamingTheField) {
  const auto dir = testing::TempDir("analysis_bad");
  const Analysis a = AnalyzeGrasps(PointObject(), Spec(), {At("g", Pose::Identity())}, AnalysisOptions{});
  const nlohmann::json good = AnalysisToJson(a);
  struct Case {
    std::string pointer;
    nlohmann::json value;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {"/grasps/0/cluster", "first", "grasps[0]: cluster: expected a number"},
      {"/grasps/0/cluster", 1e300, "cluster: must be in [-1, 1000000]"},
      {"/grasps/0/recommended_lift", "yes", "recommended_lift: expected true or false"},
      {"/slide_directions", 1e300, "slide_directions: must be in"},
      {"/object/name", 7, "object: name: expected a string"},
      {"/object/mass", 1e308, "object.mass: must be in (0, 1000] kg, got 1e+308"},
      {"/settle", nlohmann::json{{"at_rest", "no"}}, "settle: at_rest: expected true or false"},
  };
  for (const Case& c : cases) {
    nlohmann::json bad = good;
    bad[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string path = (dir / "a.json").string();
    WriteJsonFile(path, bad);
    try {
      ReadAnalysis(path);
      ADD_FAILURE() << c.pointer << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace graspscore

namespace graspscore {
namespace {

// The plain O(N·clusters) leader clustering the grid version must reproduce.
std::vector<int> BruteForceClusters(const std::vector<Grasp>& g, const ClusteringParams& p) {
  std::vector<size_t> leaders;
  std::vector<int> out;
  for (size_t i = 0; i < g.size(); ++i) {
    int c = -1;
    for (size_t k = 0; k < leaders.size() && c < 0; ++k)
      if ((g[i].X_OG.translation() - g[leaders[k]].X_OG.translation()).norm() <= p.position_threshold_m &&
          GraspAngleDistance(g[leaders[k]].X_OG.linear(), g[i].X_OG.linear()) <= p.angle_threshold_rad)
        c = static_cast<int>(k);
    if (c < 0) {
      c = static_cast<int>(leaders.size());
      leaders.push_back(i);
    }
    out.push_back(c);
  }
  return out;
}

TEST(ClusterGrasps, MatchesBruteForceLeaderClustering) {
  std::mt19937_64 rng(17);
  ClusteringParams p;
  p.position_threshold_m = 0.03;
  p.angle_threshold_rad = 0.8;
  std::vector<Grasp> grasps;
  for (int i = 0; i < 2000; ++i) grasps.push_back(At(std::to_string(i), testing::RandomPose(rng, 0.08)));
  const auto fast = ClusterGrasps(grasps, p);
  EXPECT_EQ(fast, BruteForceClusters(grasps, p));
  // The set is dense enough that clusters have several members.
  EXPECT_LT(*std::max_element(fast.begin(), fast.end()), 1900);
}

}  // namespace
}  // namespace graspscore

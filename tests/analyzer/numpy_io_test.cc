#include "analyzer/numpy_io.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "analyzer/error.h"
#include "tests/analyzer/numpy_test_util.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

// A hand pose from above: its approach axis (z in both Panda conventions) points down at a
// point 0.1034 m below its flange.
Pose HandFromAbove(const Eigen::Vector3d& flange, const Eigen::Matrix3d& R) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = flange;
  return X;
}

const Eigen::Matrix3d kZDown = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();

// A Panda hand above a point grasps it: whatever the convention, G's origin is the point
// between the pads (0.1034 m ahead of the flange), G's x the approach (down) and G's y the
// convention's closing axis: x for ACRONYM's hand, y for franka_description's.
TEST(NumpyGrasps, PandaHandPosesInEitherConventionGiveTheGraspBetweenThePads) {
  const std::filesystem::path dir = testing::TempDir("numpy_frames");
  const Pose X_OP = HandFromAbove({0.01, 0.02, 0.1534}, kZDown);
  const std::string npy = (dir / "poses.npy").string();
  testing::WriteBytes(npy, testing::NpyBytes({1, 4, 4}, testing::PoseValues(std::vector<Pose>{X_OP})));
  for (const auto& [frame, closing] : {std::pair<std::string, Eigen::Vector3d>{"acronym", X_OP.linear().col(0)},
                                       std::pair<std::string, Eigen::Vector3d>{"panda", X_OP.linear().col(1)}}) {
    const std::vector<Grasp> g = ReadNumpyGrasps(npy, frame);
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].id, "n00001");
    EXPECT_LT((g[0].X_OG.translation() - Eigen::Vector3d(0.01, 0.02, 0.05)).norm(), 1e-12) << frame;
    EXPECT_LT((g[0].X_OG.linear().col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12) << frame;
    EXPECT_LT((g[0].X_OG.linear().col(1) - closing).norm(), 1e-12) << frame;
    EXPECT_NEAR(g[0].X_OG.linear().determinant(), 1.0, 1e-12) << frame;
    EXPECT_EQ(g[0].width_m, 0.0);
    EXPECT_FALSE(g[0].label.has_value());
  }
  // In G itself the pose is the grasp.
  EXPECT_TRUE(ReadNumpyGrasps(npy, "g")[0].X_OG.isApprox(X_OP, 1e-12));
  std::filesystem::remove_all(dir);
}

// An .npz carries widths, scores and labels beside the poses; stored or deflated it reads the
// same, and float32 poses read as their values.
TEST(NumpyGrasps, AnNpzStoredOrDeflatedCarriesWidthsScoresAndLabels) {
  const std::filesystem::path dir = testing::TempDir("numpy_npz");
  const std::vector<Pose> poses = {HandFromAbove({0, 0, 0.15}, kZDown), HandFromAbove({0.02, 0, 0.16}, kZDown)};
  const std::vector<std::pair<std::string, std::string>> members = {
      {"transforms.npy", testing::NpyBytes({2, 4, 4}, testing::PoseValues(poses), true)},
      {"widths.npy", testing::NpyBytes({2}, {0.04, 0.05})},
      {"scores.npy", testing::NpyBytes({2}, {0.9, 0.1})},
      {"labels.npy", testing::NpyBytes({2}, {1, 0}, false, "|b1")}};
  // '|b1' has one byte per value: rewrite the labels' data as bytes.
  std::vector<std::pair<std::string, std::string>> fixed = members;
  std::string& labels = fixed[3].second;
  labels.resize(labels.size() - 16);
  labels += std::string("\x01\x00", 2);
  for (bool deflated : {false, true}) {
    const std::string npz = (dir / (deflated ? "d.npz" : "s.npz")).string();
    testing::WriteBytes(npz, testing::ZipBytes(fixed, deflated));
    const std::vector<Grasp> g = ReadGrasps(npz, nullptr, "acronym");
    ASSERT_EQ(g.size(), 2u) << deflated;
    EXPECT_DOUBLE_EQ(g[1].width_m, 0.05);
    EXPECT_DOUBLE_EQ(g[0].score, 0.9);
    EXPECT_EQ(g[0].label, std::optional<bool>(true));
    EXPECT_EQ(g[1].label, std::optional<bool>(false));
    EXPECT_NEAR(g[1].X_OG.translation().x(), 0.02, 1e-7);  // float32
  }
  std::filesystem::remove_all(dir);
}

// WriteNpy writes what ReadNumpyFile (and numpy) reads back.
TEST(NumpyGrasps, WriteNpyRoundTrips) {
  const std::filesystem::path dir = testing::TempDir("numpy_write");
  const std::vector<Eigen::Vector3d> rows = {{0.1, -0.2, 0.3}, {1e-9, 4, -5.5}};
  WriteNpy((dir / "rows.npy").string(), rows);
  const auto arrays = ReadNumpyFile((dir / "rows.npy").string());
  ASSERT_EQ(arrays.count("rows"), 1u);
  const NumpyArray& a = arrays.at("rows");
  EXPECT_EQ(a.shape, (std::vector<size_t>{2, 3}));
  for (size_t i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.values[3 * i + static_cast<size_t>(k)], rows[i][k]);
  std::filesystem::remove_all(dir);
}

void ExpectError(const std::string& path, const std::string& frame, const std::vector<std::string>& needles) {
  try {
    ReadGrasps(path, nullptr, frame);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST(NumpyGrasps, BadArraysAreRefusedNamingTheFileAndWhat) {
  const std::filesystem::path dir = testing::TempDir("numpy_bad");
  const auto file = [&](const std::string& name, const std::string& bytes) {
    const std::string p = (dir / name).string();
    testing::WriteBytes(p, bytes);
    return p;
  };
  const std::vector<double> one = testing::PoseValues(std::vector<Pose>{Pose::Identity()});
  const std::string good = file("good.npy", testing::NpyBytes({1, 4, 4}, one));
  ExpectError(good, "", {"good.npy", "--frame", "g, acronym or panda"});
  ExpectError(good, "fetch", {"--frame", "\"fetch\""});
  ExpectError(file("be.npy", testing::NpyBytes({1, 4, 4}, one, false, ">f8")), "g", {"be.npy", "descr", ">f8"});
  ExpectError(file("f.npy", testing::NpyBytes({1, 4, 4}, one, false, "", true)), "g", {"f.npy", "fortran_order"});
  ExpectError(file("short.npy", testing::NpyBytes({2, 4, 4}, one)), "g", {"short.npy", "truncated"});
  ExpectError(file("flat.npy", testing::NpyBytes({16}, one)), "g", {"flat.npy", "N × 4 × 4"});
  ExpectError(file("junk.npy", "not an array"), "g", {"junk.npy", "NUMPY"});
  ExpectError(file("junk.npz", "not a zip"), "g", {"junk.npz", "zip"});
  std::vector<double> skewed = one;
  skewed[1] = 0.5;  // not a rotation
  ExpectError(file("skew.npy", testing::NpyBytes({1, 4, 4}, skewed)), "g", {"skew.npy", "skew[0]"});
  ExpectError(file("w.npz", testing::ZipBytes({{"poses.npy", testing::NpyBytes({1, 4, 4}, one)},
                                               {"widths.npy", testing::NpyBytes({2}, {0.01, 0.02})}},
                                              false)),
              "g", {"w.npz", "widths", "expected 1 values"});
  // Regression (experiments/fuzz, out of memory): a member declaring far more bytes than its
  // data can hold is refused before anything is allocated for it, stored or deflated.
  for (bool deflated : {false, true}) {
    std::string zip = testing::ZipBytes({{"poses.npy", testing::NpyBytes({1, 4, 4}, one)}}, deflated);
    const size_t cd = zip.find(std::string("PK\x01\x02", 4));
    ASSERT_NE(cd, std::string::npos);
    for (int k = 0; k < 4; ++k) zip[cd + 24 + static_cast<size_t>(k)] = k == 3 ? '\x7f' : '\xff';  // 2 GiB
    ExpectError(file(deflated ? "huge_d.npz" : "huge_s.npz", zip), "g", {"poses.npy", "declares"});
  }
  // A JSON grasp file states its frame: --frame is refused there.
  ExpectError(file("g.json", R"({"schema": "graspscore.grasps/1", "grasps": []})"), "g", {"g.json", "--frame"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspscore

#include "analyzer/point_cloud.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "analyzer/error.h"
#include "analyzer/numpy_io.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

using testing::ErrorOf;
using testing::WriteText;

const std::vector<Eigen::Vector3d> kPoints = {{0.1, -0.2, 0.03}, {0.0, 0.0, 0.001}, {-0.05, 0.25, 0.12}};

void ExpectSame(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LE((a[i] - b[i]).norm(), tol) << i;
}

TEST(PointCloud, AsciiPlyAndNpyRoundTrip) {
  const auto dir = testing::TempDir("point_cloud");
  WritePly((dir / "c.ply").string(), kPoints, "test");
  ExpectSame(ReadPointCloud((dir / "c.ply").string()), kPoints, 1e-9);
  WriteNpy((dir / "c.npy").string(), kPoints);
  ExpectSame(ReadPointCloud((dir / "c.npy").string()), kPoints, 0.0);
}

TEST(PointCloud, ReadsABinaryPlyWithFloatsAndOtherPropertiesAndFacesAfterTheVertices) {
  const auto dir = testing::TempDir("point_cloud_binary");
  std::string body;
  for (const Eigen::Vector3d& p : kPoints) {
    const unsigned char grey = 7;
    for (int a = 0; a < 3; ++a) {
      const auto f = static_cast<float>(p[a]);
      body.append(reinterpret_cast<const char*>(&f), 4);
    }
    body.append(reinterpret_cast<const char*>(&grey), 1);
  }
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
  std::ofstream((dir / "b.ply").string(), std::ios::binary) << header << body;
  ExpectSame(ReadPointCloud((dir / "b.ply").string()), kPoints, 1e-7);
}

TEST(PointCloud, BadFilesAreInputErrorsNamingTheFileAndWhat) {
  const auto dir = testing::TempDir("point_cloud_bad");
  const auto error = [](const std::string& path) { return ErrorOf([&] { ReadPointCloud(path); }); };
  EXPECT_NE(error((dir / "none.ply").string()).find("no such file"), std::string::npos);
  EXPECT_NE(error(dir.string()).find("directory"), std::string::npos);
  EXPECT_NE(error(WriteText(dir / "c.xyz", "1 2 3\n")).find("extension"), std::string::npos);
  EXPECT_NE(error(WriteText(dir / "a.ply", "solid\n")).find("not a PLY"), std::string::npos);
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  const std::string short_body = WriteText(dir / "short.ply", head + "0 0 0\n");
  EXPECT_NE(error(short_body).find(short_body), std::string::npos);
  EXPECT_NE(error(short_body).find("ends before"), std::string::npos);
  EXPECT_NE(error(WriteText(dir / "nan.ply", head + "0 0 0\nnan 0 0\n")).find("vertex 1"), std::string::npos);
  EXPECT_NE(error(WriteText(dir / "far.ply", head + "0 0 0\n0 0 5e3\n")).find("10 m"), std::string::npos);
  EXPECT_NE(error(WriteText(dir / "noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"
                                              "property double y\nend_header\n0 0\n"))
                .find("x, y and z"),
            std::string::npos);
  EXPECT_NE(error(WriteText(dir / "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty double x\n"
                                                "property double y\nproperty double z\nend_header\n"))
                .find("none"),
            std::string::npos);
}

}  // namespace
}  // namespace graspscore

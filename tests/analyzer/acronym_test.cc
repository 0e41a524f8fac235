#include "analyzer/acronym.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analyzer/analysis.h"
#include "analyzer/object_io.h"
#include "tests/analyzer/acronym_test_util.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

TEST(Acronym, GraspsAreMappedFromThePandaFrameToGWithTheirLabels) {
  const std::filesystem::path dir = testing::TempDir("acronym_grasps");
  const std::vector<Grasp> grasps = ReadAcronymGrasps(testing::WriteAcronymFile(dir));
  ASSERT_EQ(grasps.size(), 2u);
  EXPECT_EQ(grasps[0].id, "a00001");
  EXPECT_EQ(grasps[0].label, std::optional<bool>(true));
  EXPECT_EQ(grasps[1].label, std::optional<bool>(false));
  // G's origin is the Panda's TCP, 15 mm above the cube's centre; its x (approach) points down and
  // its y (closing) along the world's x, the Panda's closing axis.
  EXPECT_LT((grasps[0].X_OG.translation() - Eigen::Vector3d(0, 0, 0.015)).norm(), 1e-12);
  EXPECT_LT((grasps[0].X_OG.linear().col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((grasps[0].X_OG.linear().col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(grasps[0].X_OG.linear().determinant(), 1.0, 1e-12);
  // Read as any grasps file (by its extension), and the labels reach the analysis file.
  const std::vector<Grasp> again = ReadGrasps((dir / "Box_cube_0.2.h5").string());
  ASSERT_EQ(again.size(), 2u);
  const ObjectModel cube = ReadAcronymObject((dir / "Box_cube_0.2.h5").string(), dir.string());
  const nlohmann::json doc = AnalysisToJson(AnalyzeGrasps(cube, DefaultGripperSpec(), again, AnalysisOptions{}));
  EXPECT_EQ(doc["grasps"][0]["label"], true);
  EXPECT_EQ(doc["grasps"][1]["label"], false);
  std::filesystem::remove_all(dir);
}

TEST(Acronym, TheObjectComesFromTheFileAndItsMeshRoot) {
  const std::filesystem::path dir = testing::TempDir("acronym_object");
  const std::string path = testing::WriteAcronymFile(dir);
  const ObjectModel cube = ReadAcronymObject(path, dir.string());
  EXPECT_EQ(cube.name, "cube");
  EXPECT_NEAR(cube.props_O.mass_kg, 0.2, 1e-12);
  EXPECT_NEAR(cube.props_O.com_m.x(), 0.004, 1e-12);
  EXPECT_DOUBLE_EQ(cube.friction, 0.7);
  EXPECT_EQ(cube.mass_source, MassSource::kObjectFile);
  const std::string e = testing::ErrorOf([&] { ReadAcronymObject(path, (dir / "elsewhere").string()); });
  EXPECT_NE(e.find("object/file"), std::string::npos) << e;
  EXPECT_NE(testing::ErrorOf([&] { ReadAcronymGrasps((dir / "meshes" / "Box" / "cube.obj").string()); }).find("not an HDF5"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspscore

#include "mjcf/urdf.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analyzer/error.h"
#include "analyzer/mass_properties.h"
#include "mjcf/scene.h"
#include "tests/analyzer/test_util.h"
#include "tests/mjcf/sim_test_util.h"

namespace graspscore {
namespace {

namespace fs = std::filesystem;
using UrdfTest = testing::MujocoTest;

// An OBJ with two unit-density cubes (edge 0.02 m) as two `o` groups, centred at x = 0 and
// x = 0.04.
std::string TwoCubesObj() {
  std::string s;
  int base = 1;
  for (int c = 0; c < 2; ++c) {
    s += "o cube" + std::to_string(c) + "\n";
    for (int i = 0; i < 8; ++i)
      s += "v " + std::to_string(0.04 * c + ((i & 1) ? 0.01 : -0.01)) + " " +
           std::to_string((i & 2) ? 0.01 : -0.01) + " " + std::to_string((i & 4) ? 0.01 : -0.01) + "\n";
    const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f)
      s += "f " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " +
           std::to_string(base + t[2]) + "\n";
    base += 8;
  }
  return s;
}

std::string Urdf(const std::string& mesh, const std::string& extra_link = "") {
  return R"(<?xml version="1.0"?>
<robot name="model.urdf">
  <link name="baseLink">
    <contact><lateral_friction value="0.6"/></contact>
    <inertial><origin xyz="0.5 0.5 0.5"/><mass value="0.25"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><geometry><mesh filename=")" + mesh + R"(" scale="1 1 1"/></geometry></collision>
  </link>)" + extra_link + "\n</robot>\n";
}

TEST_F(UrdfTest, OneLinkWithConvexPartsMassFromUrdfComFromMeshes) {
  const fs::path dir = testing::TempDir("urdf_two_cubes");
  testing::WriteText(dir / "cubes.obj", TwoCubesObj());
  const std::string path = testing::WriteText(dir / "model.urdf", Urdf("cubes.obj"));
  const ObjectModel o = LoadUrdfObject(path, std::nullopt);
  ASSERT_EQ(o.parts.size(), 2u);
  EXPECT_EQ(o.parts[0].shape, Shape::kMesh);
  EXPECT_NEAR(o.props_O.mass_kg, 0.25, 1e-12);
  // Two equal cubes: the CoM lies midway between them, not at the URDF's (0.5, 0.5, 0.5).
  EXPECT_NEAR(o.props_O.com_m.x(), 0.02, 1e-9);
  EXPECT_NEAR(o.props_O.com_m.y(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(o.friction, 0.6);
  // The folder's name when the robot is named after the file.
  EXPECT_EQ(o.name, dir.filename().string());
  // The given mass overrides the URDF's.
  EXPECT_NEAR(LoadUrdfObject(path, 1.5).props_O.mass_kg, 1.5, 1e-12);
  // And it simulates.
  const Scene s = BuildScene(o, DefaultGripperSpec(), SceneOptions{});
  EXPECT_TRUE(s.settled);
}

TEST_F(UrdfTest, ErrorsNameTheFile) {
  const fs::path dir = testing::TempDir("urdf_errors");
  const std::string missing = testing::WriteText(dir / "missing.urdf", Urdf("nowhere.obj"));
  try {
    LoadUrdfObject(missing, std::nullopt);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.obj"), std::string::npos) << e.what();
  }
  testing::WriteText(dir / "cubes.obj", TwoCubesObj());
  const std::string two_links = testing::WriteText(
      dir / "two.urdf", Urdf("cubes.obj", R"(<link name="other"/><joint name="j" type="fixed">
        <parent link="baseLink"/><child link="other"/></joint>)"));
  EXPECT_THROW(LoadUrdfObject(two_links, std::nullopt), InputError);
  const std::string garbage = testing::WriteText(dir / "garbage.urdf", "<robot><link");
  EXPECT_THROW(LoadUrdfObject(garbage, std::nullopt), InputError);
}

// Regression (experiments/fuzz): the friction was matched with std::regex, which recursed once
// per character of the value and overflowed the stack on a long one.
TEST_F(UrdfTest, ALongFrictionValueIsAnInputError) {
  const fs::path dir = testing::TempDir("urdf_long_friction");
  const std::string path = testing::WriteText(
      dir / "long.urdf", R"(<robot name="r"><link name="l"><contact><lateral_friction value=")" +
                             std::string(1 << 20, '7') + R"("/></contact>
      <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>)");
  try {
    LoadUrdfObject(path, 1.0);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ": contact.lateral_friction: expected a number"), std::string::npos)
        << msg.substr(0, 200);
    EXPECT_LT(msg.size(), 300u);
  }
}

// The YCB objects are real data outside the project: skipped when the folder is absent.
TEST_F(UrdfTest, YcbObjectsLoadAndSettle) {
  const fs::path ycb = fs::path(GRASPSCORE_SOURCE_DIR) / ".." / "shared" / "data" / "ycb";
  if (!fs::exists(ycb)) GTEST_SKIP() << "no YCB data at " << ycb;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(ycb)) {
    const fs::path urdf = entry.path() / "model.urdf";
    if (!fs::exists(urdf)) continue;
    const ObjectModel o = LoadUrdfObject(urdf.string(), std::nullopt);
    EXPECT_GT(o.props_O.mass_kg, 0) << urdf;
    EXPECT_FALSE(o.parts.empty()) << urdf;
    const Scene s = BuildScene(o, DefaultGripperSpec(), SceneOptions{});
    EXPECT_TRUE(s.settled) << urdf;
    EXPECT_NEAR(LowestPointZ(o, s.X_WO_settled), 0.0, 0.003) << urdf;  // on the table
    ++n;
  }
  EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace graspscore

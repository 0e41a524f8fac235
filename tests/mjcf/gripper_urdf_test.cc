#include "mjcf/gripper_urdf.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analyzer/error.h"
#include "mjcf/scene.h"
#include "tests/mjcf/sim_test_util.h"

namespace graspscore {
namespace {

using GripperUrdfTest = testing::MujocoTest;

std::string Dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspscore_gripper_urdf_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// A two-finger gripper: a 4 × 10 × 2 cm palm, fingers 5 cm ahead along the palm's +z sliding
// along ±x, each with a 2 × 1 × 3 cm pad whose inner face lies `gap`/2 off the closing plane.
std::string SmallGripperUrdf(const std::string& dir, double gap = 0.0, bool second_prismatic = true) {
  const std::string path = dir + "/small.urdf";
  const auto finger = [&](const std::string& name, int sign, bool prismatic) {
    const std::string x = std::to_string(sign * (0.005 + gap / 2));
    return "<link name=\"" + name + "\"><inertial><mass value=\"0.02\"/><inertia ixx=\"1e-6\" iyy=\"1e-6\" izz=\"1e-6\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
           "<collision><origin xyz=\"" + x + " 0 0.015\"/><geometry><box size=\"0.01 0.02 0.03\"/></geometry></collision></link>"
           "<joint name=\"" + name + "_joint\" type=\"" + (prismatic ? "prismatic" : "fixed") + "\"><parent link=\"palm\"/><child link=\"" + name +
           "\"/><origin xyz=\"0 0 0.05\"/><axis xyz=\"" + std::to_string(sign) + " 0 0\"/>"
           "<limit lower=\"0\" upper=\"0.03\" effort=\"40\" velocity=\"0.1\"/></joint>";
  };
  std::ofstream(path) << "<robot name=\"small\"><link name=\"palm\"><inertial><mass value=\"0.5\"/>"
                         "<inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
                         "<collision><origin xyz=\"0 0 0.01\"/><geometry><box size=\"0.04 0.1 0.02\"/></geometry></collision></link>" +
                             finger("left", 1, true) + finger("right", -1, second_prismatic) + "</robot>";
  return path;
}

// G follows the URDF's own statement of the gripper: the closing axis is the first finger
// joint's, the approach points from the palm to the pads, the origin lies between the pads.
TEST_F(GripperUrdfTest, AGripperUrdfMapsItsFingersAndPadsIntoG) {
  const GripperSpec s = ImportGripperUrdf(SmallGripperUrdf(Dir("map")));
  EXPECT_NEAR(s.max_opening_m, 0.06, 1e-12);  // two fingers of 3 cm
  EXPECT_NEAR(s.grip_force_N, 40, 1e-12);
  const Eigen::Matrix3d& R = s.frame.X_LG.linear();
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-9)) << R;  // approach: palm +z
  EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d::UnitX(), 1e-9)) << R;  // closing: the left finger's +x
  EXPECT_TRUE(s.frame.X_LG.translation().isApprox(Eigen::Vector3d(0, 0, 0.065), 1e-9));  // pads' centre
  EXPECT_NEAR(s.pad_length_m, 0.03, 1e-9);  // along the approach
  EXPECT_NEAR(s.pad_height_m, 0.02, 1e-9);
  EXPECT_NEAR(s.pad_center_x_m, 0.0, 1e-9);
  // The finger box's inner face on the closing plane; the palm behind the fingers.
  EXPECT_NEAR(s.finger_box.X_GB.translation().y() - s.finger_box.half_extents_m.y(), 0.0, 1e-9);
  ASSERT_EQ(s.palm_boxes.size(), 1u);
  EXPECT_NEAR(s.palm_boxes[0].X_GB.translation().x() + s.palm_boxes[0].half_extents_m.x(), -0.045, 1e-9);
  EXPECT_NE(s.tau_max_source.find("not calibrated"), std::string::npos);
}

// The imported gripper is simulated: a scene compiles with it, its fingers open to its
// opening, and written out it loads back as the same gripper.
TEST_F(GripperUrdfTest, AnImportedGripperBuildsAScenePerPadModelAndRoundTripsThroughItsFiles) {
  const std::string dir = Dir("scene");
  const GripperSpec s = ImportGripperUrdf(SmallGripperUrdf(dir));
  for (PadModel pad : {PadModel::kDome, PadModel::kBox, PadModel::kGrid}) {
    SceneOptions o;
    o.pad.model = pad;
    const Scene scene = BuildScene(testing::BoxObject({0.02, 0.02, 0.02}, 0.1, 0.8), s, o);
    const int fp = mj_name2id(scene.model.get(), mjOBJ_JOINT, "finger_plus");
    EXPECT_NEAR(scene.model->jnt_range[2 * fp + 1], 0.03, 1e-12) << PadModelName(pad);
  }
  const std::string written = WriteGripperFiles(s, dir + "/out");
  const GripperSpec back = LoadGripper(written);
  EXPECT_EQ(back.name, s.name);
  EXPECT_NEAR(back.max_opening_m, s.max_opening_m, 1e-12);
  EXPECT_TRUE(back.finger_box.X_GB.isApprox(s.finger_box.X_GB));
  EXPECT_TRUE(back.frame.X_LG.isApprox(s.frame.X_LG));
  EXPECT_NO_THROW(BuildScene(testing::BoxObject({0.02, 0.02, 0.02}, 0.1, 0.8), back, SceneOptions{}));
}

void ExpectImportError(const std::string& path, const std::vector<std::string>& needles) {
  try {
    ImportGripperUrdf(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

TEST_F(GripperUrdfTest, AGripperThatIsNotAParallelGripperIsRefusedNamingWhy) {
  ExpectImportError(SmallGripperUrdf(Dir("one"), 0.0, false), {"small.urdf", "link 'palm'", "two prismatic", "found 1"});
  ExpectImportError(SmallGripperUrdf(Dir("gap"), 0.004), {"small.urdf", "pads", "4 mm apart"});
  ExpectImportError(Dir("missing") + "/none.urdf", {"none.urdf"});
}

// The shipped Panda hand: its public facts (0.08 m of travel, the datasheet's 70 N, the tool
// centre point 0.1034 m along the hand's z, approach +z mapped to G's +x).
TEST_F(GripperUrdfTest, ThePandaHandIsTheFrankaHandInG) {
  const GripperSpec panda = LoadGripper("panda");
  EXPECT_EQ(panda.name, "panda");
  EXPECT_NEAR(panda.max_opening_m, 0.08, 1e-12);
  EXPECT_NEAR(panda.grip_force_N, 70, 1e-12);
  EXPECT_EQ(panda.frame.link, "panda_hand");
  EXPECT_TRUE(panda.frame.X_LG.linear().col(0).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(panda.frame.X_LG.linear().col(1).isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  EXPECT_NEAR(panda.frame.X_LG.translation().z(), 0.1034, 1e-4);
  EXPECT_NO_THROW(BuildScene(testing::BoxObject({0.02, 0.02, 0.02}, 0.1, 0.8), panda, SceneOptions{}));
  EXPECT_EQ(LoadGripper("fetch").name, "fetch");
}

}  // namespace
}  // namespace graspscore

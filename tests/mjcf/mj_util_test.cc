#include "mjcf/mj_util.h"

#include <gtest/gtest.h>

#include <thread>

#include "tests/mjcf/sim_test_util.h"

namespace graspscore {
namespace {

using MjUtilTest = testing::MujocoTest;

TEST_F(MjUtilTest, ErrorHandlerThrowsInsteadOfExiting) {
  InstallMujocoHandlers();
  try {
    mju_error("something went wrong");
    FAIL() << "mju_error returned";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("something went wrong"), std::string::npos);
  }
}

TEST_F(MjUtilTest, WarningsAreCountedNotPrinted) {
  const std::uint64_t before = MujocoWarningCount();
  mju_warning("a test warning");
  ExpectWarnings(1);
  EXPECT_EQ(MujocoWarningCount(), before + 1);
  EXPECT_EQ(LastMujocoWarning(), "a test warning");
}

TEST_F(MjUtilTest, InstallingTwiceFromThreadsIsHarmless) {
  std::thread a([] { InstallMujocoHandlers(); });
  std::thread b([] { InstallMujocoHandlers(); });
  a.join();
  b.join();
  EXPECT_THROW(mju_error("x"), MujocoError);
}

TEST_F(MjUtilTest, CompilesFromMemoryWithIncludes) {
  const ModelPtr m = CompileMjcf(
      {{"main.xml", "<mujoco><include file=\"part.xml\"/></mujoco>"},
       {"part.xml",
        "<mujoco><worldbody><body name=\"b\"><freejoint/><geom size=\"0.1\"/></body>"
        "</worldbody></mujoco>"}},
      "main.xml", "test");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->nbody, 2);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "b"), 0);
}

TEST_F(MjUtilTest, CompileErrorCarriesMujocoMessage) {
  try {
    CompileMjcf({{"main.xml", "<mujoco><worldbody><geom type=\"box\" size=\"-1 1 1\"/>"
                              "</worldbody></mujoco>"}},
                "main.xml", "bad scene");
    FAIL() << "compiled a box with a negative size";
  } catch (const MujocoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad scene"), std::string::npos) << msg;
    EXPECT_NE(msg.find("size"), std::string::npos) << msg;
  }
}

TEST_F(MjUtilTest, DataWarningsAreReadFromCounters) {
  const ModelPtr m = CompileMjcf(
      {{"main.xml", "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body>"
                    "</worldbody></mujoco>"}},
      "main.xml", "test");
  DataPtr d = MakeData(m.get());
  EXPECT_EQ(DataWarningCount(d.get()), 0);
  EXPECT_EQ(DataWarningText(d.get()), "");
  d->qvel[0] = std::nan("");
  mj_step(m.get(), d.get());  // MuJoCo resets the state and warns (bad qvel)
  ExpectWarnings(1);
  EXPECT_GE(DataWarningCount(d.get()), 1);
  EXPECT_NE(DataWarningText(d.get()).find("bad qvel"), std::string::npos);
}

}  // namespace
}  // namespace graspscore

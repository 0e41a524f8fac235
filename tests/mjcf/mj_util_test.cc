#include "mjcf/mj_util.h"

#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <string>
#include <thread>
#include <vector>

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

// A plain TEST, not the fixture (whose SetUp installs the handlers): ctest runs every test in
// a process of its own, so there these threads race for the first installation. Run with the
// rest of the executable, the handlers are in place already, and the test still checks that
// calling again from many threads keeps them working on every thread, loses no warning count,
// and replaces nothing.
TEST(MjUtilInstallTest, ConcurrentInstallsGiveEveryThreadTheHandlersAndLaterOnesChangeNothing) {
  constexpr int kThreads = 8;
  const std::uint64_t count_before = MujocoWarningCount();
  const std::string main_last_before = LastMujocoWarning();
  std::latch start(kThreads);
  std::vector<std::string> last(kThreads), error(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      start.arrive_and_wait();  // all call it at once
      InstallMujocoHandlers();
      // Without the handlers MuJoCo would print, or exit the process: checked below.
      if (mju_user_error == nullptr || mju_user_warning == nullptr) return;
      const std::string n = std::to_string(i);
      mju_warning(("warning from thread " + n).c_str());
      last[static_cast<size_t>(i)] = LastMujocoWarning();
      try {
        mju_error(("error from thread " + n).c_str());
      } catch (const MujocoError& e) {
        error[static_cast<size_t>(i)] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  ASSERT_NE(mju_user_error, nullptr);
  ASSERT_NE(mju_user_warning, nullptr);
  for (int i = 0; i < kThreads; ++i) {
    const std::string n = std::to_string(i);
    // Each thread reads its own last warning, and gets its error as an exception.
    EXPECT_EQ(last[static_cast<size_t>(i)], "warning from thread " + n);
    EXPECT_EQ(error[static_cast<size_t>(i)], "MuJoCo: error from thread " + n);
  }
  // Every warning counted once; this thread's last warning is not theirs.
  EXPECT_EQ(MujocoWarningCount(), count_before + kThreads);
  EXPECT_EQ(LastMujocoWarning(), main_last_before);

  // Later installations do nothing: a handler set after the first one stays in place, and
  // the count carries on.
  static std::atomic<int> custom_calls;
  custom_calls = 0;
  void (*const ours)(const char*) = mju_user_warning;
  void (*const custom)(const char*) = [](const char*) { custom_calls.fetch_add(1); };
  mju_user_warning = custom;
  std::thread a([] { InstallMujocoHandlers(); });
  std::thread b([] { InstallMujocoHandlers(); });
  a.join();
  b.join();
  InstallMujocoHandlers();
  const bool kept = mju_user_warning == custom;
  mju_warning("to whichever handler is set");
  mju_user_warning = ours;
  EXPECT_TRUE(kept) << "a later InstallMujocoHandlers() replaced the warning handler";
  EXPECT_EQ(custom_calls.load(), 1);
  EXPECT_EQ(MujocoWarningCount(), count_before + kThreads);
  mju_warning("counted again");
  EXPECT_EQ(MujocoWarningCount(), count_before + kThreads + 1);
  EXPECT_EQ(LastMujocoWarning(), "counted again");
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

// graspscore observe: a set-up in which no camera sees the object is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/analyzer/test_util.h"
#include "tests/cli/cli_test_util.h"

namespace graspscore {
namespace {

// Before: cameras 99 m away wrote an empty cloud and exited 0.
TEST(CliObserve, CamerasThatSeeNothingAreRefusedNamingTheirRanges) {
  const testing::ScratchDir dir("cli_observe_far");
  const testing::Result r =
      testing::RunCli("observe --object can --views 2 --width 32 --height 24 --distance-range 99 99 --out " + (dir / "obs"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--distance-range 99 99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no camera saw can"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "obs/cloud.ply"));
}

}  // namespace
}  // namespace graspscore

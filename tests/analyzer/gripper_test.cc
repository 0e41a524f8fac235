#include "analyzer/gripper.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "analyzer/error.h"
#include "tests/analyzer/test_util.h"

namespace graspscore {
namespace {

TEST(GripperSpec, ShippedFetchSpecMatchesTheFetchFacts) {
  const GripperSpec s = DefaultGripperSpec();
  EXPECT_EQ(s.name, "fetch");
  EXPECT_DOUBLE_EQ(s.max_opening_m, 0.10);
  EXPECT_DOUBLE_EQ(s.grip_force_N, 100.0);
  // The thesis: the Fetch gripper resists most about z and least about y (closing axis).
  EXPECT_GT(s.params.tau_max_Nm.z(), s.params.tau_max_Nm.x());
  EXPECT_GT(s.params.tau_max_Nm.x(), s.params.tau_max_Nm.y());
  ASSERT_EQ(s.palm_boxes.size(), 1u);
  // gripper_link spans x ∈ [−0.154, −0.032].
  const auto& palm = s.palm_boxes[0];
  EXPECT_NEAR(palm.X_GB.translation().x() - palm.half_extents_m.x(), -0.154, 1e-12);
  EXPECT_NEAR(palm.X_GB.translation().x() + palm.half_extents_m.x(), -0.032, 1e-12);
}

TEST(GripperBoxesAt, FingersOpenSymmetricallyWithInnerFacesAtHalfWidth) {
  const GripperSpec s = DefaultGripperSpec();
  const auto boxes = GripperBoxesAt(s, 0.06);
  ASSERT_EQ(boxes.size(), s.palm_boxes.size() + 2);
  const GripperBox& plus = boxes[boxes.size() - 2];
  const GripperBox& minus = boxes[boxes.size() - 1];
  EXPECT_NEAR(plus.X_GB.translation().y() - plus.half_extents_m.y(), 0.03, 1e-12);
  EXPECT_NEAR(minus.X_GB.translation().y() + minus.half_extents_m.y(), -0.03, 1e-12);
}

TEST(GripperSpec, RejectsNonPositiveTorqueLimitNamingTheField) {
  const auto dir = testing::TempDir("gripper_bad");
  nlohmann::json j = nlohmann::json::parse(
      R"({"schema":"graspscore.gripper/1","tau_max_Nm":[0.5,-0.1,1.0],
          "finger_box":{"center_m":[0,0.007,0],"half_extents_m":[0.03,0.007,0.0132]}})");
  const std::string path = testing::WriteText(dir / "g.json", j.dump());
  try {
    ReadGripperSpec(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos);
    EXPECT_NE(msg.find("tau_max_Nm[1]"), std::string::npos);
    EXPECT_NE(msg.find("-0.1"), std::string::npos);
  }
}

TEST(ApplyLimits, OverridesTorqueLimitsAndThreshold) {
  const auto dir = testing::TempDir("limits");
  const std::string path = testing::WriteText(
      dir / "limits.json",
      R"({"schema":"graspscore.limits/1","tau_max_Nm":[0.3,0.05,0.9],"margin_threshold":0.8})");
  GripperSpec s = DefaultGripperSpec();
  ApplyLimits(path, s);
  EXPECT_EQ(s.params.tau_max_Nm, Eigen::Vector3d(0.3, 0.05, 0.9));
  EXPECT_DOUBLE_EQ(s.ranking.margin_threshold, 0.8);
  EXPECT_NE(s.tau_max_source.find(path), std::string::npos);
}

// Regression (experiments/fuzz): fields of the wrong type escaped as nlohmann_json exceptions,
// and a huge recommended_count was converted to int (undefined behaviour).
TEST(GripperSpec, WrongTypesAndOutOfRangeCountsAreInputErrorsNamingTheField) {
  const auto dir = testing::TempDir("gripper_types");
  const std::string box = R"({"center_m":[0,0.007,0],"half_extents_m":[0.03,0.007,0.0132]})";
  const auto spec = [&](const std::string& extra) {
    return R"({"schema":"graspscore.gripper/1","tau_max_Nm":[1,0.1,2],"finger_box":)" + box +
           extra + "}";
  };
  const std::pair<std::string, std::string> cases[] = {
      {R"(,"name":5)", "name: expected a string, got 5"},
      {R"(,"mjcf":true)", "mjcf: expected a string, got true"},
      {R"(,"tau_max_source":[])", "tau_max_source: expected a string, got []"},
      {R"(,"pad":{"center_x_m":"x"})", "pad: center_x_m: expected a number, got \"x\""},
      {R"(,"palm_boxes":[5])", "palm_boxes[0]: expected a JSON object, got 5"},
      {R"(,"palm_boxes":[{"name":7,"center_m":[0,0,0],"half_extents_m":[1,1,1]}])",
       "palm_boxes[0]: name: expected a string, got 7"},
      {R"(,"ranking":{"recommended_count":1e300})",
       "ranking: recommended_count: must be at most 2147483647, got 1e+300"},
  };
  for (const auto& [extra, expect] : cases) {
    const std::string path = testing::WriteText(dir / "g.json", spec(extra));
    try {
      ReadGripperSpec(path);
      ADD_FAILURE() << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": " + expect), std::string::npos)
          << extra << " -> " << e.what();
    }
  }
}

}  // namespace
}  // namespace graspscore

#include "validator/params.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "analyzer/error.h"

namespace graspscore {
namespace {

TEST(ValidatorParamsTest, DefaultsAreTheDesignsProtocol) {
  const ValidatorParams p;
  EXPECT_DOUBLE_EQ(p.rotated_rad, 5 * kDegree);
  EXPECT_DOUBLE_EQ(p.slipped_m, 0.01);
  EXPECT_DOUBLE_EQ(p.lift_height_m, 0.10);
  EXPECT_DOUBLE_EQ(p.lift_speed_mps, 0.1);
  // Slow enough that the lift adds at most (π/2)·v/ramp = 0.31 m/s² (3.2 % of g) to the load.
  EXPECT_LE(0.5 * 3.14159265 * p.lift_speed_mps / p.test_ramp_time_s, 0.033 * 9.81);
  EXPECT_GT(p.hold_load_ramp_s, 0.0);
  EXPECT_DOUBLE_EQ(p.lift_hold_s, 1.0);
  EXPECT_DOUBLE_EQ(p.hold_time_s, 5.0);
  EXPECT_DOUBLE_EQ(p.slide_distance_m, 0.10);
  EXPECT_DOUBLE_EQ(p.slide_speed_mps, 0.1);
}

TEST(ValidatorParamsTest, JsonRoundTrip) {
  ValidatorParams p;
  p.hold_time_s = 2.5;
  p.stop_when_decided = false;
  p.approach_checks = 3;
  p.critical_constant_loads = false;
  p.critical_tolerance = 0.01;
  const ValidatorParams back = ValidatorParamsFromJson(ValidatorParamsToJson(p), "test");
  EXPECT_EQ(ValidatorParamsToJson(back), ValidatorParamsToJson(p));
}

// Issue 10's protocol, kept for comparisons: the slow ramps and 0.5 s rest windows.
TEST(ValidatorParamsTest, RampProtocolIsIssue10s) {
  const ValidatorParams p = RampProtocol();
  EXPECT_FALSE(p.critical_constant_loads);
  EXPECT_EQ(p.rest_window_s, 0.5);
  EXPECT_TRUE(ValidatorParams{}.critical_constant_loads);
  EXPECT_EQ(ValidatorParamsFromJson(nlohmann::json{{"critical_constant_loads", false}}, "p").critical_constant_loads,
            false);
}

TEST(ValidatorParamsTest, BadValuesNameTheField) {
  try {
    ValidatorParamsFromJson(nlohmann::json{{"lift_speed_mps", -1}}, "params.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("params.json: lift_speed_mps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json{{"hold_time", 5}}, "p"), InputError);
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json{{"stop_when_decided", 1}}, "p"), InputError);
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json{{"critical_constant_loads", "yes"}}, "p"), InputError);
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json{{"critical_tolerance", 0}}, "p"), InputError);
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json{{"critical_hold_s", -1}}, "p"), InputError);
  EXPECT_THROW(ValidatorParamsFromJson(nlohmann::json::array(), "p"), InputError);
}

}  // namespace
}  // namespace graspscore

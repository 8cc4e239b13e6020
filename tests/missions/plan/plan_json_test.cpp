#include "missions/plan/plan_json.hpp"

#include <gtest/gtest.h>

#include "tests/missions/plan/plan_test_util.hpp"

namespace plumbline::missions {
namespace {

constexpr const char* kPlan = R"({
  "format": "plumbline.plan", "version": 1, "name": "two holes", "units": "m",
  "points": [
    {"id": "H1", "x": 1.5, "y": 2.25, "z": 3.0, "tolerance_mm": 3, "description": "left"},
    {"id": "H2", "x": 1.6, "y": 2.25}
  ],
  "groups": [{"id": "bracket", "points": ["H1", "H2"], "relative_tolerance_mm": 1.5}]
})";

TEST(PlanJson, ReadsPointsGroupsAndDefaults) {
  const PlanParseResult r = parse_plan_json(kPlan, {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  const Plan& plan = *r.plan;
  EXPECT_EQ(plan.name, "two holes");
  ASSERT_EQ(plan.points.size(), 2u);
  EXPECT_EQ(plan.points[0].id, "H1");
  EXPECT_EQ(plan.points[0].p_B, Eigen::Vector3d(1.5, 2.25, 3.0));
  EXPECT_TRUE(plan.points[0].has_z);
  EXPECT_DOUBLE_EQ(plan.points[0].tolerance, 0.003);
  EXPECT_EQ(plan.points[0].line, 4);
  EXPECT_FALSE(plan.points[1].has_z);
  EXPECT_DOUBLE_EQ(plan.points[1].tolerance, 0.005);  // the default
  EXPECT_EQ(plan.points[1].line, 5);
  ASSERT_EQ(plan.groups.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.groups[0].relative_tolerance, 0.0015);
}

TEST(PlanJson, RoundTripsThroughPlanToJson) {
  const PlanParseResult first = parse_plan_json(kPlan, {});
  ASSERT_TRUE(first.ok());
  const PlanParseResult second = parse_plan_json(plan_to_json(*first.plan), {});
  ASSERT_TRUE(second.ok()) << errors_of(second);
  ASSERT_EQ(second.plan->points.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(second.plan->points[i].id, first.plan->points[i].id);
    EXPECT_EQ(second.plan->points[i].p_B, first.plan->points[i].p_B);
    EXPECT_EQ(second.plan->points[i].has_z, first.plan->points[i].has_z);
    EXPECT_DOUBLE_EQ(second.plan->points[i].tolerance, first.plan->points[i].tolerance);
  }
  EXPECT_EQ(second.plan->groups[0].point_ids, first.plan->groups[0].point_ids);
}

TEST(PlanJson, MillimeterUnitsAreScaled) {
  const PlanParseResult r = parse_plan_json(R"({"units": "mm", "points": [{"id": "a", "x": 1500, "y": 20}]})", {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_DOUBLE_EQ(r.plan->points[0].p_B.x(), 1.5);
}

TEST(PlanJson, SyntaxErrorNamesLineAndColumn) {
  const PlanParseResult r = parse_plan_json("{\n  \"points\": [\n    {\"id\": \"a\", \"x\": 1,, \"y\": 2}\n  ]\n}", {});
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 3);
  EXPECT_GT(r.errors[0].column, 10);
  EXPECT_NE(r.errors[0].message.find("syntax"), std::string::npos);
}

TEST(PlanJson, FieldErrorsNameThePointAndItsLine) {
  const PlanParseResult r = parse_plan_json(R"({"points": [
    {"id": "a", "x": 1, "y": 2},
    {"id": "b", "x": "one", "y": 2},
    {"x": 1}
  ]})", {});
  ASSERT_FALSE(r.ok());
  const std::string e = errors_of(r);
  EXPECT_NE(e.find("f:3: points[1].x: expected a finite number"), std::string::npos) << e;
  EXPECT_NE(e.find("f:4: points[2].id: missing"), std::string::npos) << e;
  EXPECT_NE(e.find("f:4: points[2].y: missing"), std::string::npos) << e;
  EXPECT_FALSE(r.plan.has_value());  // rejected whole
}

TEST(PlanJson, ANumberTooLargeForADoubleIsAnErrorNotACrash) {
  // Found by fuzz_plan_json: nlohmann throws out_of_range (not parse_error) on 666666E666666.
  const PlanParseResult r = parse_plan_json(R"({"points": [{"id": "a", "x": 666666E666666, "y": 2}]})", {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors.at(0).message.find("JSON error"), std::string::npos) << errors_of(r);
}

TEST(PlanJson, WrongFormatOrVersionIsRejected) {
  EXPECT_FALSE(parse_plan_json(R"({"format": "other", "points": [{"id": "a", "x": 1, "y": 2}]})", {}).ok());
  EXPECT_FALSE(parse_plan_json(R"({"version": 2, "points": [{"id": "a", "x": 1, "y": 2}]})", {}).ok());
  EXPECT_FALSE(parse_plan_json(R"([1, 2])", {}).ok());
  EXPECT_FALSE(parse_plan_json(R"({"points": {}})", {}).ok());
}

}  // namespace
}  // namespace plumbline::missions

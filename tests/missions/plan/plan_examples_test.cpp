// The example plans shipped in missions/examples parse, and the CSV and DXF brackets agree.
#include <gtest/gtest.h>

#include "missions/plan/plan_format.hpp"
#include "tests/missions/plan/plan_test_util.hpp"

namespace plumbline::missions {
namespace {

PlanParseResult load(const std::string& name) {
  return parse_plan_file("missions/examples/" + name, std::nullopt, {});
}

TEST(PlanExamples, SinglePointAndSquare) {
  const PlanParseResult single = load("single-point.json");
  ASSERT_TRUE(single.ok()) << errors_of(single);
  EXPECT_EQ(single.plan->points.size(), 1u);
  const PlanParseResult square = load("square-100mm.json");
  ASSERT_TRUE(square.ok()) << errors_of(square);
  ASSERT_EQ(square.plan->points.size(), 4u);
  ASSERT_EQ(square.plan->groups.size(), 1u);
  EXPECT_NEAR((square.plan->points[2].p_B - square.plan->points[0].p_B).norm(), 0.1 * std::sqrt(2.0), 1e-9);
}

TEST(PlanExamples, BracketCsvAndDxfHoldTheSameTwentyPoints) {
  const PlanParseResult csv = load("bracket-20.csv");
  const PlanParseResult dxf = load("bracket-20.dxf");
  ASSERT_TRUE(csv.ok()) << errors_of(csv);
  ASSERT_TRUE(dxf.ok()) << errors_of(dxf);
  ASSERT_EQ(csv.plan->points.size(), 20u);
  ASSERT_EQ(dxf.plan->points.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(csv.plan->points[i].id, dxf.plan->points[i].id);
    EXPECT_LT((csv.plan->points[i].p_B - dxf.plan->points[i].p_B).norm(), 1e-9) << csv.plan->points[i].id;
  }
}

TEST(PlanExamples, UnknownExtensionAndMissingFileAreErrors) {
  EXPECT_FALSE(parse_plan_file("missions/examples/bracket-20.pdf", std::nullopt, {}).ok());
  EXPECT_FALSE(parse_plan_file("missions/examples/nonexistent.json", std::nullopt, {}).ok());
  EXPECT_TRUE(parse_plan_file("missions/examples/bracket-20.csv", PlanFormat::kCsv, {}).ok());
}

}  // namespace
}  // namespace plumbline::missions

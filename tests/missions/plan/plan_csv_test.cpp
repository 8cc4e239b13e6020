#include "missions/plan/plan_csv.hpp"

#include <gtest/gtest.h>

#include "tests/missions/plan/plan_test_util.hpp"

namespace plumbline::missions {
namespace {

PlanParseResult parse(const std::string& text, std::optional<std::string> columns = std::nullopt) {
  PlanParseOptions options;
  options.columns = std::move(columns);
  return parse_plan_csv(text, options);
}

TEST(PlanCsv, HeaderlessFiveColumnsArePNEZD) {
  const PlanParseResult r = parse("101,2000.5,1000.25,3.0,drill\n102,2001.5,1001.25,3.1,drill 2\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  const PlanPoint& p = r.plan->points[0];
  EXPECT_EQ(p.id, "101");
  EXPECT_DOUBLE_EQ(p.p_B.x(), 1000.25);  // easting
  EXPECT_DOUBLE_EQ(p.p_B.y(), 2000.5);   // northing
  EXPECT_DOUBLE_EQ(p.p_B.z(), 3.0);
  EXPECT_EQ(p.description, "drill");
  EXPECT_EQ(r.plan->points[1].line, 2);
}

TEST(PlanCsv, ColumnsOptionSelectsPENZD) {
  const PlanParseResult r = parse("101,1000.25,2000.5,3.0,drill\n", "PENZD");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_DOUBLE_EQ(r.plan->points[0].p_B.x(), 1000.25);
  EXPECT_DOUBLE_EQ(r.plan->points[0].p_B.y(), 2000.5);
}

TEST(PlanCsv, HeaderNamesXYZMapToEastNorthUp) {
  const PlanParseResult r = parse("Name,x,y,z,description\nA,1.0,2.0,3.0,first\nB,1.5,2.5,3.0,second\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_EQ(r.plan->points[0].p_B, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(r.plan->points[1].line, 3);
}

TEST(PlanCsv, HeaderInAnyOrderWithTolerance) {
  const PlanParseResult r = parse("northing;easting;point;tolerance_mm\n2,5;1,25;P1;3\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_DOUBLE_EQ(r.plan->points[0].p_B.x(), 1.25);  // decimal comma with semicolons
  EXPECT_DOUBLE_EQ(r.plan->points[0].p_B.y(), 2.5);
  EXPECT_DOUBLE_EQ(r.plan->points[0].tolerance, 0.003);
  EXPECT_FALSE(r.plan->points[0].has_z);
}

TEST(PlanCsv, TabAndSpaceDelimitedWithQuotesAndComments) {
  const PlanParseResult tab = parse("# exported\n1\t10.0\t20.0\t3.0\t\"bracket, left\"\n");
  ASSERT_TRUE(tab.ok()) << errors_of(tab);
  EXPECT_EQ(tab.plan->points[0].description, "bracket, left");
  EXPECT_EQ(tab.plan->points[0].line, 2);
  const PlanParseResult space = parse("1   10.0  20.0 3.0 fire damper anchor\n");
  ASSERT_TRUE(space.ok()) << errors_of(space);
  EXPECT_EQ(space.plan->points[0].description, "fire damper anchor");
  EXPECT_DOUBLE_EQ(space.plan->points[0].p_B.x(), 20.0);
}

TEST(PlanCsv, TwoDimensionalListHasNoZ) {
  const PlanParseResult r = parse("P,E,N\nA,1.0,2.0\nB,3.0,4.0\n");
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_FALSE(r.plan->points[0].has_z);
  EXPECT_EQ(r.plan->points[1].p_B, Eigen::Vector3d(3.0, 4.0, 0.0));
  const PlanParseResult headerless = parse("A,2.0,1.0\r\nB,4.0,3.0\r\n");  // PNE
  ASSERT_TRUE(headerless.ok()) << errors_of(headerless);
  EXPECT_DOUBLE_EQ(headerless.plan->points[0].p_B.x(), 1.0);
}

TEST(PlanCsv, BadNumberNamesLineAndColumn) {
  const PlanParseResult r = parse("1,10.0,20.0,3.0,a\n2,1O.5,20.0,3.0,b\n");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_EQ(r.errors[0].column, 3);
  EXPECT_EQ(r.errors[0].field, "northing");
  EXPECT_EQ(r.errors[0].message, "'1O.5' is not a number");
}

TEST(PlanCsv, ShortRowsAndUnknownLayoutsAreErrors) {
  EXPECT_EQ(parse("1,10.0,20.0,3.0,a\n2,10.0\n").errors.at(0).line, 2);
  EXPECT_FALSE(parse("1,2,3,4,5,6\n").ok());  // six columns: needs --columns
  EXPECT_FALSE(parse("1,2,3\n", "PXE").ok());
  EXPECT_FALSE(parse("foo,bar\n1,2\n").ok());  // a header with no known names
  EXPECT_FALSE(parse("").ok());
}

TEST(PlanCsv, DuplicateIdsRejectTheWholeFile) {
  const PlanParseResult r = parse("1,10,20,3,a\n2,11,20,3,b\n1,12,20,3,c\n");
  ASSERT_FALSE(r.ok());
  EXPECT_FALSE(r.plan.has_value());
  EXPECT_EQ(r.errors.at(0).line, 3);
  EXPECT_NE(r.errors.at(0).message.find("first on line 1"), std::string::npos);
}

}  // namespace
}  // namespace plumbline::missions

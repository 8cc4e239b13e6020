#include "missions/plan/plan_dxf.hpp"

#include <gtest/gtest.h>

#include "tests/missions/plan/plan_test_util.hpp"

namespace plumbline::missions {
namespace {

std::string pair(int code, const std::string& value) { return std::to_string(code) + "\n" + value + "\n"; }

std::string point(const std::string& layer, double x, double y, double z) {
  return pair(0, "POINT") + pair(8, layer) + pair(10, std::to_string(x)) + pair(20, std::to_string(y)) +
         pair(30, std::to_string(z));
}

std::string text(const std::string& layer, double x, double y, const std::string& label) {
  return pair(0, "TEXT") + pair(8, layer) + pair(10, std::to_string(x)) + pair(20, std::to_string(y)) +
         pair(30, "0") + pair(40, "0.1") + pair(1, label);
}

std::string drawing(const std::string& entities, int insunits = 6) {
  return pair(0, "SECTION") + pair(2, "HEADER") + pair(9, "$INSUNITS") + pair(70, std::to_string(insunits)) +
         pair(0, "ENDSEC") + pair(0, "SECTION") + pair(2, "ENTITIES") + entities + pair(0, "ENDSEC") + pair(0, "EOF");
}

TEST(PlanDxf, PointsTakeTheNearestLabelOnTheirLayer) {
  const std::string dxf = drawing(point("DRILL", 1.0, 2.0, 3.0) + point("DRILL", 1.2, 2.0, 3.0) +
                                  text("DRILL", 1.21, 2.01, "B") + text("DRILL", 1.01, 2.01, "A") +
                                  text("NOTES", 1.0, 2.0, "not a label") +
                                  pair(0, "LINE") + pair(8, "DRILL") + pair(10, "0") + pair(20, "0") + pair(30, "0") +
                                  pair(11, "1") + pair(21, "1") + pair(31, "0"));
  const PlanParseResult r = parse_plan_dxf(dxf, {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  ASSERT_EQ(r.plan->points.size(), 2u);  // the LINE is ignored
  EXPECT_EQ(r.plan->points[0].id, "A");
  EXPECT_EQ(r.plan->points[1].id, "B");
  EXPECT_EQ(r.plan->points[0].p_B, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_TRUE(r.plan->points[0].has_z);
  EXPECT_EQ(r.plan->points[0].line, 15);  // the "0 / POINT" pair of the first entity
}

TEST(PlanDxf, UnlabelledFlatPointsAreNumberedAndTwoDimensional) {
  const PlanParseResult r = parse_plan_dxf(drawing(point("0", 1500.0, 2500.0, 0.0) + point("0", 1600.0, 2500.0, 0.0), 4), {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_EQ(r.plan->points[0].id, "P1");
  EXPECT_FALSE(r.plan->points[0].has_z);
  EXPECT_EQ(r.plan->points[1].p_B, Eigen::Vector3d(1.6, 2.5, 0.0));  // millimeters
}

TEST(PlanDxf, DrawingsWithoutPointsOrNotDxfAreErrors) {
  EXPECT_FALSE(parse_plan_dxf(drawing(text("0", 0, 0, "x")), {}).ok());
  EXPECT_FALSE(parse_plan_dxf("hello", {}).ok());
  EXPECT_FALSE(parse_plan_dxf(drawing(point("0", 1, 2, 3), 9), {}).ok());  // unsupported units
}

}  // namespace
}  // namespace plumbline::missions

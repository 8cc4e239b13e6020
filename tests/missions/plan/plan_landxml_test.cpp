#include "missions/plan/plan_landxml.hpp"

#include <gtest/gtest.h>

#include "tests/missions/plan/plan_test_util.hpp"

namespace plumbline::missions {
namespace {

constexpr const char* kLandXml = R"(<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
  <Units><Metric linearUnit="meter"/></Units>
  <Project name="level 3 anchors"/>
  <CgPoints>
    <CgPoint name="A1" desc="anchor">5002.500 1001.250 3.000</CgPoint>
    <CgPoint name="A2" code="sleeve">5003.500 1002.250</CgPoint>
    <CgPoint name="A3" pntRef="A1"/>
  </CgPoints>
</LandXML>
)";

TEST(PlanLandXml, ReadsNorthingEastingElevation) {
  const PlanParseResult r = parse_plan_landxml(kLandXml, {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_EQ(r.plan->name, "level 3 anchors");
  ASSERT_EQ(r.plan->points.size(), 2u);  // the pntRef is skipped
  const PlanPoint& a1 = r.plan->points[0];
  EXPECT_EQ(a1.id, "A1");
  EXPECT_EQ(a1.description, "anchor");
  EXPECT_EQ(a1.p_B, Eigen::Vector3d(1001.25, 5002.5, 3.0));
  EXPECT_EQ(a1.line, 6);
  EXPECT_FALSE(r.plan->points[1].has_z);
  EXPECT_EQ(r.plan->points[1].description, "sleeve");
}

TEST(PlanLandXml, MillimeterUnits) {
  const PlanParseResult r = parse_plan_landxml(
      R"(<LandXML><Units><Metric linearUnit="millimeter"/></Units><CgPoints><CgPoint name="a">2000 1000 3000</CgPoint></CgPoints></LandXML>)",
      {});
  ASSERT_TRUE(r.ok()) << errors_of(r);
  EXPECT_EQ(r.plan->points[0].p_B, Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(PlanLandXml, ErrorsNameTheLine) {
  const PlanParseResult bad_xml = parse_plan_landxml("<LandXML>\n<CgPoints>\n<CgPoint name=\"a\">1 2 3</CgPnt>\n", {});
  ASSERT_FALSE(bad_xml.ok());
  EXPECT_EQ(bad_xml.errors[0].line, 3);
  const PlanParseResult bad_number =
      parse_plan_landxml("<LandXML>\n<CgPoints>\n<CgPoint name=\"a\">1 two 3</CgPoint>\n</CgPoints></LandXML>", {});
  ASSERT_FALSE(bad_number.ok());
  EXPECT_EQ(bad_number.errors[0].line, 3);
  EXPECT_NE(bad_number.errors[0].message.find("'two'"), std::string::npos);
  EXPECT_FALSE(parse_plan_landxml("<LandXML><CgPoints/></LandXML>", {}).ok());
  EXPECT_FALSE(parse_plan_landxml("<LandXML><CgPoints><CgPoint name=\"a\">1</CgPoint></CgPoints></LandXML>", {}).ok());
}

}  // namespace
}  // namespace plumbline::missions

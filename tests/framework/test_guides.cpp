#include <gtest/gtest.h>

#include <limits>

#include "framework/error.h"
#include "framework/guides.h"

using namespace autorig;
using nlohmann::json;

TEST(GuideSpreading, JointsAreEvenlySpacedFromStartToEnd) {
  auto p = spread_along({{0, 0, 0}, {0, 10, 0}}, 6);
  ASSERT_EQ(p.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(p[i].y(), 2.0 * static_cast<double>(i), 1e-12);
}

TEST(GuideSpreading, APolylineIsFollowedByArcLength) {
  // An L of total length 4: the joints land every 1 unit along it, turning the corner.
  auto p = spread_along({{0, 0, 0}, {3, 0, 0}, {3, 1, 0}}, 5);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_NEAR((p[1] - Vec3(1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((p[3] - Vec3(3, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((p[4] - Vec3(3, 1, 0)).norm(), 0, 1e-12);
}

TEST(GuideSpreading, AsManyPointsAsJointsAreTakenAsGiven) {
  std::vector<Vec3> pts = {{0, 0, 0}, {5, 0, 0}, {6, 0, 0}};
  EXPECT_EQ(spread_along(pts, 3), pts);
}

TEST(GuideSpreading, AnyChainLengthFitsTheSameLine) {
  for (std::size_t n : {2u, 3u, 8u, 1001u}) {
    auto p = spread_along({{0, 0, 0}, {0, 0, -50}}, n);
    ASSERT_EQ(p.size(), n);
    EXPECT_NEAR(p.front().z(), 0, 1e-12);
    EXPECT_NEAR(p.back().z(), -50, 1e-12);
  }
}

TEST(Guides, PerJointPositionsWinOverSpreadOnes) {
  ModuleGuides g;
  parse_guides(json::parse(R"({"start": [0,0,0], "end": [0,3,0], "joints": {"2": [9,9,9]}})"),
               "t.json", "/modules/0/guides", {{"1", "a_1"}, {"2", "a_2"}, {"end", "a_end"}}, g);
  auto p = g.chain("", {"a_1", "a_2", "a_end"});
  EXPECT_NEAR(p[0].y(), 0, 1e-12);
  EXPECT_EQ(p[1], Vec3(9, 9, 9));
  EXPECT_NEAR(p[2].y(), 3, 1e-12);
}

TEST(Guides, AGuideForAnUnknownJointIsAnError) {
  ModuleGuides g;
  try {
    parse_guides(json::parse(R"({"joints": {"7": [0,0,0]}})"), "t.json", "/modules/0/guides",
                 {{"1", "a_1"}}, g);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.pointer(), "/modules/0/guides/joints/7");
    EXPECT_NE(std::string(e.what()).find("unknown joint"), std::string::npos);
  }
}

TEST(Guides, NonFinitePositionsAreRejected) {
  json bad = json::array({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  EXPECT_THROW(read_point(bad, "g.json", "/joints/x"), Error);
  EXPECT_THROW(read_point(json::parse("[0, null, 0]"), "g.json", "/joints/x"), Error);
  EXPECT_THROW(read_point(json::parse("[0, 0]"), "g.json", "/joints/x"), Error);
}

TEST(Guides, UnplacedJointsNameWhatWasExpected) {
  ModuleGuides g;
  g.file = "t.json";
  g.pointer = "/modules/3/guides";
  try {
    g.chain("", {"tail_C_1"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tail_C_1"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos);
  }
}

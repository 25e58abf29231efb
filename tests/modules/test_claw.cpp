#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

json pincer_guides() {
  return {{"base", {80, 110, 10}},
          {"upper", {{"start", {84, 112, 12}}, {"end", {96, 112, 18}}}},
          {"lower", {{"start", {84, 108, 12}}, {"end", {94, 106, 16}}}}};
}

TEST(Claw, DefaultClawIsABaseAndTwoFingersOfTwoJointsAndAnEnd) {
  auto claw = create_module("claw", "claw", Side::left, json::object(), "lower_arm_L_wrist");
  auto chains = claw->chains();
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_EQ(chains[0].ids, (Ids{"claw_L_base"}));
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[1].key, "upper");
  EXPECT_EQ(chains[1].ids, (Ids{"claw_L_upper_1", "claw_L_upper_2", "claw_L_upper_end"}));
  EXPECT_EQ(chains[1].attach, "claw_L_base");
  EXPECT_EQ(chains[2].key, "lower");
  EXPECT_EQ(chains[2].ids, (Ids{"claw_L_lower_1", "claw_L_lower_2", "claw_L_lower_end"}));
  EXPECT_EQ(chains[2].attach, "claw_L_base");
  EXPECT_EQ(claw->extra_guide_keys(), (Ids{"base"}));
}

TEST(Claw, LengthOneGivesEachFingerOneJointAndAnEnd) {
  auto claw = create_module("claw", "pincer", Side::right, {{"length", 1}});
  EXPECT_EQ(ids_of(*claw), (Ids{"pincer_R_base", "pincer_R_upper_1", "pincer_R_upper_end",
                                "pincer_R_lower_1", "pincer_R_lower_end"}));
}

TEST(Claw, LengthSevenGivesEachFingerSevenJointsAndAnEnd) {
  auto claw = create_module("claw", "claw", Side::left, {{"length", 7}});
  EXPECT_EQ(ids_of(*claw).size(), 1u + 8u + 8u);
  EXPECT_EQ(chain_of(*claw, "lower").ids[6], "claw_L_lower_7");
}

TEST(Claw, BaseFollowsItsPointAndTheFingersTheirLines) {
  auto claw = create_module("claw", "claw", Side::left, {{"length", 2}});
  auto placed = place(*claw, pincer_guides());
  expect_near(placed.at("claw_L_base"), {80, 110, 10});
  expect_near(placed.at("claw_L_upper_1"), {84, 112, 12});
  expect_near(placed.at("claw_L_upper_2"), {90, 112, 15});
  expect_near(placed.at("claw_L_upper_end"), {96, 112, 18});
  expect_near(placed.at("claw_L_lower_end"), {94, 106, 16});
  EXPECT_EQ(placed.size(), 7u);
}

TEST(Claw, APerJointGuideWinsOverTheBasePoint) {
  auto claw = create_module("claw", "claw", Side::left);
  json guides = pincer_guides();
  guides["joints"] = {{"base", {79, 111, 9}}, {"lower_end", {93, 104, 17}}};
  auto placed = place(*claw, guides);
  expect_near(placed.at("claw_L_base"), {79, 111, 9});
  expect_near(placed.at("claw_L_lower_end"), {93, 104, 17});
}

TEST(Claw, AMissingBaseGuideIsAnErrorNamingTheBase) {
  auto claw = create_module("claw", "claw", Side::left);
  json guides = pincer_guides();
  guides.erase("base");
  std::string message = error_of([&] { place(*claw, guides); });
  EXPECT_NE(message.find("claw_L_base"), std::string::npos) << message;
}

TEST(Claw, AMissingFingerGuideIsAnErrorNamingTheFinger) {
  auto claw = create_module("claw", "claw", Side::left);
  json guides = pincer_guides();
  guides.erase("lower");
  std::string message = error_of([&] { place(*claw, guides); });
  EXPECT_NE(message.find("claw_L_lower_1"), std::string::npos) << message;
}

TEST(Claw, LengthZeroIsAnError) {
  EXPECT_THROW(create_module("claw", "claw", Side::left, {{"length", 0}}), Error);
}

}  // namespace
}  // namespace autorig::testing

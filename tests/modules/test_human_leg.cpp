#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

json standing_leg() {
  return {{"joints",
           {{"hip", {9, 95, 0}},
            {"knee", {10, 50, 2}},
            {"ankle", {10, 8, -2}},
            {"ball", {10, 2, 10}},
            {"toe", {10, 1, 17}}}}};
}

TEST(HumanLeg, IsHipKneeAnkleBallAndToeWithTheToeAsItsEnd) {
  auto leg = create_module("human_leg", "leg", Side::left, json::object(), "root_C_cog");
  auto chains = leg->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].ids,
            (Ids{"leg_L_hip", "leg_L_knee", "leg_L_ankle", "leg_L_ball", "leg_L_toe"}));
}

TEST(HumanLeg, BendsInThePlaneOfHipKneeAndAnkle) {
  auto leg = create_module("human_leg", "leg", Side::right);
  EXPECT_EQ(leg->chains()[0].plane, (Ids{"leg_R_hip", "leg_R_knee", "leg_R_ankle"}));
}

TEST(HumanLeg, RightLegUsesTheRightSideLabel) {
  auto leg = create_module("human_leg", "leg", Side::right);
  EXPECT_EQ(ids_of(*leg).front(), "leg_R_hip");
}

TEST(HumanLeg, TwistJointsHangFromTheHipAndTheKnee) {
  auto leg = create_module("human_leg", "leg", Side::left, {{"twist_joints", 3}});
  auto chains = leg->chains();
  ASSERT_EQ(chains.size(), 7u);
  for (std::size_t i = 1; i <= 3; ++i) {
    EXPECT_EQ(chains[i].ids, (Ids{"leg_L_thigh_twist_" + std::to_string(i)}));
    EXPECT_EQ(chains[i].attach, "leg_L_hip");
    EXPECT_EQ(chains[i + 3].ids, (Ids{"leg_L_shin_twist_" + std::to_string(i)}));
    EXPECT_EQ(chains[i + 3].attach, "leg_L_knee");
  }
}

TEST(HumanLeg, TwistJointsSitAtEvenFractionsOfTheThighAndTheShin) {
  auto leg = create_module("human_leg", "leg", Side::left, {{"twist_joints", 3}});
  auto placed = place(*leg, standing_leg());
  const Vec3 hip(9, 95, 0), knee(10, 50, 2), ankle(10, 8, -2);
  expect_near(placed.at("leg_L_thigh_twist_1"), hip + 0.25 * (knee - hip));
  expect_near(placed.at("leg_L_thigh_twist_3"), hip + 0.75 * (knee - hip));
  expect_near(placed.at("leg_L_shin_twist_2"), knee + 0.5 * (ankle - knee));
  expect_near(placed.at("leg_L_toe"), {10, 1, 17});
}

TEST(HumanLeg, TwistJointsAreZeroToSix) {
  EXPECT_EQ(ids_of(*create_module("human_leg", "leg", Side::left, {{"twist_joints", 0}})).size(),
            5u);
  EXPECT_EQ(ids_of(*create_module("human_leg", "leg", Side::left, {{"twist_joints", 6}})).size(),
            17u);
  EXPECT_THROW(create_module("human_leg", "leg", Side::left, {{"twist_joints", 7}}), Error);
}

TEST(HumanLeg, HasNoCorrectiveShoulderOption) {
  EXPECT_THROW(create_module("human_leg", "leg", Side::left, {{"corrective_shoulder", true}}),
               Error);
}

TEST(HumanLeg, AMissingToeGuideIsAnErrorNamingTheToe) {
  auto leg = create_module("human_leg", "leg", Side::left);
  json guides = standing_leg();
  guides["joints"].erase("toe");
  std::string message = error_of([&] { place(*leg, guides); });
  EXPECT_NE(message.find("leg_L_toe"), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(QuadrupedLeg, HindLegIsHipKneeHockPawAndToe) {
  auto leg = create_module("quadruped_leg", "hind_leg", Side::left, json::object(), "spine_C_1");
  auto chains = leg->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].ids, (Ids{"hind_leg_L_hip", "hind_leg_L_knee", "hind_leg_L_hock",
                                "hind_leg_L_paw", "hind_leg_L_toe"}));
}

TEST(QuadrupedLeg, FrontLegStartsAtTheShoulderBlade) {
  auto leg = create_module("quadruped_leg", "front_leg", Side::right, {{"front", true}});
  EXPECT_EQ(ids_of(*leg), (Ids{"front_leg_R_scapula", "front_leg_R_shoulder", "front_leg_R_elbow",
                               "front_leg_R_wrist", "front_leg_R_paw", "front_leg_R_toe"}));
}

TEST(QuadrupedLeg, BendsAtTheKneeOrTheElbow) {
  auto hind = create_module("quadruped_leg", "hind_leg", Side::left);
  EXPECT_EQ(hind->chains()[0].plane, (Ids{"hind_leg_L_hip", "hind_leg_L_knee", "hind_leg_L_hock"}));
  auto front = create_module("quadruped_leg", "front_leg", Side::left, {{"front", true}});
  EXPECT_EQ(front->chains()[0].plane,
            (Ids{"front_leg_L_shoulder", "front_leg_L_elbow", "front_leg_L_wrist"}));
}

TEST(QuadrupedLeg, FollowsOnePointPerJoint) {
  auto leg = create_module("quadruped_leg", "hind_leg", Side::left);
  auto placed = place(
      *leg, {{"points", {{8, 56, -24}, {9, 38, -16}, {9, 16, -28}, {9, 3, -25}, {9, 0, -21}}}});
  expect_near(placed.at("hind_leg_L_knee"), {9, 38, -16});
  expect_near(placed.at("hind_leg_L_hock"), {9, 16, -28});
  expect_near(placed.at("hind_leg_L_toe"), {9, 0, -21});
}

TEST(QuadrupedLeg, HasNoTwistOption) {
  EXPECT_THROW(create_module("quadruped_leg", "leg", Side::left, {{"twist_joints", 1}}), Error);
}

TEST(QuadrupedLeg, AnUnguidedLegIsAnError) {
  auto leg = create_module("quadruped_leg", "leg", Side::left, {{"front", true}});
  std::string message = error_of([&] { place(*leg, json::object()); });
  EXPECT_NE(message.find("leg_L_scapula"), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

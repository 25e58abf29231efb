#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

// A left arm in T-pose along +X, facing +Z: upper arm 30 long, forearm 24.
json t_pose() {
  return {{"points", {{2, 145, 3}, {17, 145, 0}, {47, 145, 0}, {71, 145, 0}, {79, 145, 0}}}};
}

TEST(HumanArm, MainChainIsClavicleShoulderElbowWristAndEnd) {
  auto arm = create_module("human_arm", "arm", Side::left, json::object(), "spine_C_5");
  auto chains = arm->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].key, "");
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].labels, (Ids{"clavicle", "shoulder", "elbow", "wrist", "end"}));
  EXPECT_EQ(chains[0].ids,
            (Ids{"arm_L_clavicle", "arm_L_shoulder", "arm_L_elbow", "arm_L_wrist", "arm_L_end"}));
}

TEST(HumanArm, BendsInThePlaneOfShoulderElbowAndWrist) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"twist_joints", 1}});
  EXPECT_EQ(arm->chains()[0].plane, (Ids{"arm_L_shoulder", "arm_L_elbow", "arm_L_wrist"}));
}

TEST(HumanArm, EndJointTakesTheTemplatesEndLabel) {
  Naming naming;
  naming.end_label = "tip";
  auto arm = create_module("human_arm", "arm", Side::right, json::object(), "", naming);
  EXPECT_EQ(ids_of(*arm).back(), "arm_R_tip");
}

TEST(HumanArm, CorrectiveShoulderAddsThreeOneJointChainsOnTheClavicle) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", true}});
  auto chains = arm->chains();
  ASSERT_EQ(chains.size(), 4u);
  EXPECT_EQ(chains[0].key, "");  // the main chain first: the correctives hang from it
  Ids expected = {"arm_L_shoulder_fwd", "arm_L_shoulder_back", "arm_L_shoulder_up"};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(chains[i + 1].ids, (Ids{expected[i]}));
    EXPECT_EQ(chains[i + 1].attach, "arm_L_clavicle");
  }
}

TEST(HumanArm, WithoutCorrectiveShoulderThereAreNoCorrectiveJoints) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", false}});
  EXPECT_EQ(ids_of(*arm).size(), 5u);
}

TEST(HumanArm, CorrectivesSitForwardBackAndAboveTheShoulder) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", true}});
  auto placed = place(*arm, t_pose());
  const Vec3 shoulder(17, 145, 0);
  expect_near(placed.at("arm_L_shoulder"), shoulder);
  // A fifth of the 30-long upper arm: 6 forward (+Z), back (-Z) and up (+Y).
  expect_near(placed.at("arm_L_shoulder_fwd"), shoulder + Vec3(0, 0, 6));
  expect_near(placed.at("arm_L_shoulder_back"), shoulder + Vec3(0, 0, -6));
  expect_near(placed.at("arm_L_shoulder_up"), shoulder + Vec3(0, 6, 0));
}

TEST(HumanArm, CorrectivesOfAMirroredArmAreTheMirrorImage) {
  auto left = create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", true}});
  auto right = create_module("human_arm", "arm", Side::right, {{"corrective_shoulder", true}});
  // An A-pose arm, down and a little forward, so no axis lines up with the world.
  json left_guides = {
      {"points", {{2, 145, 3}, {17, 144, 0}, {38, 124, 6}, {55, 106, 12}, {60, 100, 14}}}};
  json right_guides = {
      {"points", {{-2, 145, 3}, {-17, 144, 0}, {-38, 124, 6}, {-55, 106, 12}, {-60, 100, 14}}}};
  auto l = place(*left, left_guides);
  auto r = place(*right, right_guides);
  for (const char* label : {"shoulder_fwd", "shoulder_back", "shoulder_up"}) {
    Vec3 p = l.at(std::string("arm_L_") + label);
    expect_near(r.at(std::string("arm_R_") + label), Vec3(-p.x(), p.y(), p.z()));
  }
  // Still forward, back and up of the shoulder, and square to the upper arm.
  const Vec3 shoulder(17, 144, 0), upper_arm = Vec3(38, 124, 6) - shoulder;
  EXPECT_GT(l.at("arm_L_shoulder_fwd").z(), shoulder.z());
  EXPECT_LT(l.at("arm_L_shoulder_back").z(), shoulder.z());
  EXPECT_GT(l.at("arm_L_shoulder_up").y(), shoulder.y());
  EXPECT_NEAR((l.at("arm_L_shoulder_up") - shoulder).dot(upper_arm), 0.0, 1e-9);
  EXPECT_NEAR((l.at("arm_L_shoulder_fwd") - shoulder).norm(), 0.2 * upper_arm.norm(), 1e-9);
}

TEST(HumanArm, ACorrectiveJointWithItsOwnGuideStaysThere) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", true}});
  json guides = t_pose();
  guides["joints"] = {{"shoulder_up", {17, 160, 1}}};
  expect_near(place(*arm, guides).at("arm_L_shoulder_up"), {17, 160, 1});
}

TEST(HumanArm, ACorrectiveOrTwistJointCanBePlacedByAPointUnderItsLabel) {
  auto arm = create_module("human_arm", "arm", Side::left,
                           {{"corrective_shoulder", true}, {"twist_joints", 1}});
  json guides = t_pose();
  guides["shoulder_back"] = {16, 147, -9};
  guides["forearm_twist_1"] = {60, 146, 0};
  auto placed = place(*arm, guides);
  expect_near(placed.at("arm_L_shoulder_back"), {16, 147, -9});
  expect_near(placed.at("arm_L_forearm_twist_1"), {60, 146, 0});
  expect_near(placed.at("arm_L_upperarm_twist_1"), {32, 145, 0});
}

TEST(HumanArm, TwistJointsHangFromTheShoulderAndTheElbow) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"twist_joints", 2}});
  auto chains = arm->chains();
  ASSERT_EQ(chains.size(), 5u);
  EXPECT_EQ(chains[1].ids, (Ids{"arm_L_upperarm_twist_1"}));
  EXPECT_EQ(chains[2].ids, (Ids{"arm_L_upperarm_twist_2"}));
  EXPECT_EQ(chains[3].ids, (Ids{"arm_L_forearm_twist_1"}));
  EXPECT_EQ(chains[4].ids, (Ids{"arm_L_forearm_twist_2"}));
  EXPECT_EQ(chains[1].attach, "arm_L_shoulder");
  EXPECT_EQ(chains[2].attach, "arm_L_shoulder");
  EXPECT_EQ(chains[3].attach, "arm_L_elbow");
  EXPECT_EQ(chains[4].attach, "arm_L_elbow");
}

TEST(HumanArm, TwistJointsSpreadEvenlyAlongTheUpperArmAndTheForearm) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"twist_joints", 2}});
  auto placed = place(*arm, t_pose());
  expect_near(placed.at("arm_L_upperarm_twist_1"), {27, 145, 0});
  expect_near(placed.at("arm_L_upperarm_twist_2"), {37, 145, 0});
  expect_near(placed.at("arm_L_forearm_twist_1"), {55, 145, 0});
  expect_near(placed.at("arm_L_forearm_twist_2"), {63, 145, 0});
}

TEST(HumanArm, OneTwistJointSitsHalfwayAndSixIsTheMost) {
  auto one = create_module("human_arm", "arm", Side::left, {{"twist_joints", 1}});
  expect_near(place(*one, t_pose()).at("arm_L_forearm_twist_1"), {59, 145, 0});
  auto six = create_module("human_arm", "arm", Side::left,
                           {{"twist_joints", 6}, {"corrective_shoulder", true}});
  EXPECT_EQ(ids_of(*six).size(), 5u + 12u + 3u);
  EXPECT_EQ(place(*six, t_pose()).size(), 20u);
  EXPECT_THROW(create_module("human_arm", "arm", Side::left, {{"twist_joints", 7}}), Error);
  EXPECT_THROW(create_module("human_arm", "arm", Side::left, {{"twist_joints", -1}}), Error);
}

TEST(HumanArm, CorrectiveShoulderMustBeTrueOrFalse) {
  EXPECT_THROW(create_module("human_arm", "arm", Side::left, {{"corrective_shoulder", 1}}), Error);
}

TEST(HumanArm, HasNoLengthOption) {
  EXPECT_THROW(create_module("human_arm", "arm", Side::left, {{"length", 4}}), Error);
}

TEST(HumanArm, UnguidedArmIsAnErrorNamingTheClavicle) {
  auto arm = create_module("human_arm", "arm", Side::left, {{"twist_joints", 1}});
  std::string message = error_of([&] { place(*arm, {{"joints", {{"elbow", {40, 145, 0}}}}}); });
  EXPECT_NE(message.find("arm_L_clavicle"), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

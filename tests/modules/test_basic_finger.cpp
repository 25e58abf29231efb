#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(BasicFinger, LengthThreeGivesThreeJointsAndAnEnd) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 3}});
  EXPECT_EQ(ids_of(*finger), (Ids{"finger_L_1", "finger_L_2", "finger_L_3", "finger_L_end"}));
}

TEST(BasicFinger, DefaultLengthIsThree) {
  auto finger = create_module("basic_finger", "finger", Side::left);
  EXPECT_EQ(finger->options().integer("length"), 3);
  EXPECT_EQ(ids_of(*finger).size(), 4u);
}

TEST(BasicFinger, LengthOneGivesOneJointAndAnEnd) {
  auto finger = create_module("basic_finger", "finger", Side::right, {{"length", 1}});
  EXPECT_EQ(ids_of(*finger), (Ids{"finger_R_1", "finger_R_end"}));
}

TEST(BasicFinger, LengthTwoGivesTwoJointsAndAnEnd) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 2}});
  EXPECT_EQ(ids_of(*finger), (Ids{"finger_L_1", "finger_L_2", "finger_L_end"}));
}

TEST(BasicFinger, LengthSevenNumbersItsJointsFromOneToSeven) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 7}});
  EXPECT_EQ(ids_of(*finger), (Ids{"finger_L_1", "finger_L_2", "finger_L_3", "finger_L_4",
                                  "finger_L_5", "finger_L_6", "finger_L_7", "finger_L_end"}));
}

TEST(BasicFinger, IsOneChainHangingFromTheModulesParent) {
  auto finger =
      create_module("basic_finger", "finger", Side::left, {{"length", 7}}, "hand_L_wrist");
  auto chains = finger->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].key, "");
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].labels, (Ids{"1", "2", "3", "4", "5", "6", "7", "end"}));
  EXPECT_EQ(finger->spec().parent, "hand_L_wrist");
}

TEST(BasicFinger, NamingPatternPaddingAndEndLabelComeFromTheTemplate) {
  Naming naming;
  naming.pattern = "{side}_{name}{index}";
  naming.side_labels = {"l", "r", "c"};
  naming.end_label = "tip";
  naming.padding = 2;
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 2}}, "", naming);
  EXPECT_EQ(ids_of(*finger), (Ids{"l_finger01", "l_finger02", "l_fingertip"}));
}

TEST(BasicFinger, SpreadsItsJointsEvenlyFromStartToEnd) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 3}});
  auto placed = place(*finger, {{"start", {0, 0, 0}}, {"end", {6, 3, 0}}});
  auto p = positions(placed, ids_of(*finger));
  expect_near(p[0], {0, 0, 0});
  expect_near(p[1], {2, 1, 0});
  expect_near(p[2], {4, 2, 0});
  expect_near(p[3], {6, 3, 0});
}

TEST(BasicFinger, PerJointGuideWinsOverTheLine) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 3}});
  auto placed =
      place(*finger, {{"start", {0, 0, 0}}, {"end", {3, 0, 0}}, {"joints", {{"2", {1, 5, 0}}}}});
  expect_near(placed.at("finger_L_1"), {0, 0, 0});
  expect_near(placed.at("finger_L_2"), {1, 5, 0});
  expect_near(placed.at("finger_L_3"), {2, 0, 0});
}

TEST(BasicFinger, UnguidedFingerIsAnErrorNamingTheJoint) {
  auto finger = create_module("basic_finger", "finger", Side::left, {{"length", 2}});
  std::string message = error_of([&] { place(*finger, json::object()); });
  EXPECT_NE(message.find("finger_L_1"), std::string::npos) << message;
}

TEST(BasicFinger, LengthZeroIsAnError) {
  EXPECT_THROW(create_module("basic_finger", "finger", Side::left, {{"length", 0}}), Error);
}

TEST(BasicFinger, LengthThatIsNotAnIntegerIsAnError) {
  EXPECT_THROW(create_module("basic_finger", "finger", Side::left, {{"length", "3"}}), Error);
  EXPECT_THROW(create_module("basic_finger", "finger", Side::left, {{"length", 2.5}}), Error);
}

TEST(BasicFinger, UnknownOptionIsAnErrorSuggestingTheRealOne) {
  std::string message = error_of([] {
    create_module("basic_finger", "finger", Side::left, {{"lenght", 3}});
  });
  EXPECT_NE(message.find("length"), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

// basic_finger beyond what every basic chain type shares (test_basic_types.cpp).
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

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

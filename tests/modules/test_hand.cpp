#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(Hand, DefaultHandHasFiveFingersThumbFirstEachOnTheWrist) {
  auto hand = create_module("hand", "hand", Side::left, json::object(), "arm_L_wrist");
  EXPECT_EQ(chain_keys(*hand), (Ids{"thumb", "index", "middle", "ring", "pinky"}));
  for (const ChainDef& chain : hand->chains()) EXPECT_EQ(chain.attach, "") << chain.key;
  EXPECT_EQ(chain_of(*hand, "thumb").ids,
            (Ids{"hand_thumb_L_1", "hand_thumb_L_2", "hand_thumb_L_end"}));
  EXPECT_EQ(chain_of(*hand, "pinky").ids,
            (Ids{"hand_pinky_L_1", "hand_pinky_L_2", "hand_pinky_L_3", "hand_pinky_L_end"}));
  EXPECT_EQ(ids_of(*hand).size(), 3u + 4u * 4u);
}

TEST(Hand, FingerLengthOneGivesEachFingerOneJointAndAnEnd) {
  auto hand = create_module("hand", "hand", Side::right, {{"finger_lengths", {1}}});
  for (const ChainDef& chain : hand->chains())
    EXPECT_EQ(chain.ids, (Ids{"hand_" + chain.key + "_R_1", "hand_" + chain.key + "_R_end"}));
}

TEST(Hand, FingerLengthTwoGivesEachFingerTwoJointsAndAnEnd) {
  auto hand = create_module("hand", "hand", Side::left, {{"finger_lengths", {2}}});
  EXPECT_EQ(chain_of(*hand, "middle").ids,
            (Ids{"hand_middle_L_1", "hand_middle_L_2", "hand_middle_L_end"}));
  EXPECT_EQ(ids_of(*hand).size(), 15u);
}

TEST(Hand, FingerLengthSevenGivesEachFingerSevenJointsAndAnEnd) {
  auto hand = create_module("hand", "hand", Side::left, {{"finger_lengths", {7}}});
  ChainDef ring = chain_of(*hand, "ring");
  ASSERT_EQ(ring.ids.size(), 8u);
  EXPECT_EQ(ring.ids[6], "hand_ring_L_7");
  EXPECT_EQ(ring.ids[7], "hand_ring_L_end");
  EXPECT_EQ(ids_of(*hand).size(), 40u);
}

TEST(Hand, EachFingerCanHaveItsOwnLength) {
  auto hand = create_module("hand", "hand", Side::left, {{"finger_lengths", {1, 2, 7, 2, 1}}});
  std::vector<std::size_t> sizes;
  for (const ChainDef& chain : hand->chains()) sizes.push_back(chain.ids.size());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{2, 3, 8, 3, 2}));
}

TEST(Hand, FingersAreTheRiggersToChoose) {
  auto hand =
      create_module("hand", "paw", Side::left,
                    {{"fingers", {"inner", "middle", "outer"}}, {"finger_lengths", {2, 3, 2}}});
  EXPECT_EQ(chain_keys(*hand), (Ids{"inner", "middle", "outer"}));
  EXPECT_EQ(chain_of(*hand, "outer").ids,
            (Ids{"paw_outer_L_1", "paw_outer_L_2", "paw_outer_L_end"}));
}

TEST(Hand, LengthsThatDoNotMatchTheFingersAreAnError) {
  std::string message = error_of([] {
    create_module("hand", "hand", Side::left, {{"finger_lengths", {2, 3}}});
  });
  EXPECT_NE(message.find("finger_lengths"), std::string::npos) << message;
  EXPECT_THROW(create_module("hand", "hand", Side::left, {{"finger_lengths", {3, 3, 3, 3, 3, 3}}}),
               Error);
  EXPECT_THROW(create_module("hand", "hand", Side::left, {{"finger_lengths", json::array()}}),
               Error);
}

TEST(Hand, AFingerLengthBelowOneIsAnError) {
  EXPECT_THROW(create_module("hand", "hand", Side::left, {{"finger_lengths", {2, 3, 0, 3, 3}}}),
               Error);
}

TEST(Hand, FingerNamesMustBeNonEmptyAndDistinct) {
  EXPECT_THROW(create_module("hand", "hand", Side::left, {{"fingers", json::array()}}), Error);
  EXPECT_THROW(create_module("hand", "hand", Side::left,
                             {{"fingers", {"index", "index"}}, {"finger_lengths", {3}}}),
               Error);
  EXPECT_THROW(create_module("hand", "hand", Side::left,
                             {{"fingers", {"index", ""}}, {"finger_lengths", {3}}}),
               Error);
  EXPECT_THROW(
      create_module("hand", "hand", Side::left, {{"fingers", {"start"}}, {"finger_lengths", {3}}}),
      Error);
  EXPECT_THROW(create_module("hand", "hand", Side::left, {{"fingers", "thumb"}}), Error);
}

TEST(Hand, EachFingerIsPlacedByTheGuideOfItsName) {
  auto hand = create_module("hand", "hand", Side::left,
                            {{"fingers", {"thumb", "index"}}, {"finger_lengths", {1, 3}}});
  auto placed = place(*hand, {{"thumb", {{"start", {74, 143, 2}}, {"end", {84, 141, 8}}}},
                              {"index", {{"start", {81, 145, 2}}, {"end", {90, 145, 5}}}}});
  expect_near(placed.at("hand_thumb_L_1"), {74, 143, 2});
  expect_near(placed.at("hand_thumb_L_end"), {84, 141, 8});
  expect_near(placed.at("hand_index_L_2"), {84, 145, 3});
  expect_near(placed.at("hand_index_L_end"), {90, 145, 5});
  EXPECT_EQ(placed.size(), 6u);
}

TEST(Hand, AJointGuideNamesTheFingerAndTheIndexOrTheFullId) {
  auto hand = create_module("hand", "hand", Side::left,
                            {{"fingers", {"thumb", "index"}}, {"finger_lengths", {1}}});
  EXPECT_EQ(chain_of(*hand, "index").labels, (Ids{"index_1", "index_end"}));
  auto placed =
      place(*hand, {{"thumb", {{"start", {74, 143, 2}}, {"end", {84, 141, 8}}}},
                    {"index", {{"start", {81, 145, 2}}, {"end", {90, 145, 5}}}},
                    {"joints", {{"thumb_end", {85, 140, 9}}, {"hand_index_L_1", {80, 145, 2}}}}});
  expect_near(placed.at("hand_thumb_L_1"), {74, 143, 2});
  expect_near(placed.at("hand_thumb_L_end"), {85, 140, 9});
  expect_near(placed.at("hand_index_L_1"), {80, 145, 2});
}

TEST(Hand, AFingerWithoutGuidesIsAnErrorNamingIt) {
  auto hand = create_module("hand", "hand", Side::left,
                            {{"fingers", {"thumb", "index"}}, {"finger_lengths", {2}}});
  std::string message = error_of([&] {
    place(*hand, {{"thumb", {{"start", {0, 0, 0}}, {"end", {1, 0, 0}}}}});
  });
  EXPECT_NE(message.find("hand_index_L_1"), std::string::npos) << message;
  EXPECT_NE(message.find("\"index\""), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

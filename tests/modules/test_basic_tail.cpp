#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(BasicTail, DefaultLengthIsEightJointsAndAnEnd) {
  auto tail = create_module("basic_tail", "tail", Side::center);
  EXPECT_EQ(ids_of(*tail), (Ids{"tail_C_1", "tail_C_2", "tail_C_3", "tail_C_4", "tail_C_5",
                                "tail_C_6", "tail_C_7", "tail_C_8", "tail_C_end"}));
}

TEST(BasicTail, LengthOneGivesOneJointAndAnEnd) {
  auto tail = create_module("basic_tail", "tail", Side::center, {{"length", 1}});
  EXPECT_EQ(ids_of(*tail), (Ids{"tail_C_1", "tail_C_end"}));
}

TEST(BasicTail, LengthTwoGivesTwoJointsAndAnEnd) {
  auto tail = create_module("basic_tail", "tail", Side::center, {{"length", 2}});
  EXPECT_EQ(ids_of(*tail), (Ids{"tail_C_1", "tail_C_2", "tail_C_end"}));
}

TEST(BasicTail, LengthSevenGivesSevenJointsAndAnEndInOneChain) {
  auto tail = create_module("basic_tail", "tail", Side::center, {{"length", 7}});
  auto chains = tail->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].ids, (Ids{"tail_C_1", "tail_C_2", "tail_C_3", "tail_C_4", "tail_C_5",
                                "tail_C_6", "tail_C_7", "tail_C_end"}));
}

TEST(BasicTail, LengthZeroIsAnError) {
  EXPECT_THROW(create_module("basic_tail", "tail", Side::center, {{"length", 0}}), Error);
}

TEST(BasicTail, EveryJointCanBePlacedByItsFullId) {
  auto tail = create_module("basic_tail", "tail", Side::center, {{"length", 1}});
  auto placed =
      place(*tail, {{"joints", {{"tail_C_1", {0, 90, -10}}, {"tail_C_end", {0, 80, -40}}}}});
  expect_near(placed.at("tail_C_1"), {0, 90, -10});
  expect_near(placed.at("tail_C_end"), {0, 80, -40});
}

TEST(BasicTail, AGuideForAJointItDoesNotHaveIsAnError) {
  auto tail = create_module("basic_tail", "tail", Side::center, {{"length", 2}});
  std::string message = error_of([&] { place(*tail, {{"joints", {{"tail_C_3", {0, 0, 0}}}}}); });
  EXPECT_NE(message.find("tail_C_3"), std::string::npos) << message;
}

}  // namespace
}  // namespace autorig::testing

#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(BasicChain, LengthIsRequired) {
  std::string message = error_of([] { create_module("basic_chain", "strap", Side::center); });
  EXPECT_NE(message.find("length"), std::string::npos) << message;
}

TEST(BasicChain, LengthOneGivesOneJointAndAnEnd) {
  auto chain = create_module("basic_chain", "strap", Side::center, {{"length", 1}});
  EXPECT_EQ(ids_of(*chain), (Ids{"strap_C_1", "strap_C_end"}));
}

TEST(BasicChain, LengthTwoGivesTwoJointsAndAnEnd) {
  auto chain = create_module("basic_chain", "strap", Side::left, {{"length", 2}});
  EXPECT_EQ(ids_of(*chain), (Ids{"strap_L_1", "strap_L_2", "strap_L_end"}));
}

TEST(BasicChain, LengthSevenGivesSevenJointsAndAnEndInOneChain) {
  auto chain = create_module("basic_chain", "strap", Side::right, {{"length", 7}});
  auto chains = chain->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].ids.size(), 8u);
  EXPECT_EQ(chains[0].ids.front(), "strap_R_1");
  EXPECT_EQ(chains[0].ids[6], "strap_R_7");
  EXPECT_EQ(chains[0].ids.back(), "strap_R_end");
}

TEST(BasicChain, LengthOverAThousandIsAnError) {
  EXPECT_THROW(create_module("basic_chain", "strap", Side::center, {{"length", 1001}}), Error);
}

TEST(BasicChain, FollowsAPolylineByArcLength) {
  auto chain = create_module("basic_chain", "strap", Side::center, {{"length", 3}});
  // An L-shaped guide 6 long: four joints every 2 along it, one of them past the corner.
  auto placed = place(*chain, {{"points", {{0, 0, 0}, {0, 3, 0}, {3, 3, 0}}}});
  expect_near(placed.at("strap_C_1"), {0, 0, 0});
  expect_near(placed.at("strap_C_2"), {0, 2, 0});
  expect_near(placed.at("strap_C_3"), {1, 3, 0});
  expect_near(placed.at("strap_C_end"), {3, 3, 0});
}

}  // namespace
}  // namespace autorig::testing

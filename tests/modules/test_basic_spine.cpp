#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(BasicSpine, DefaultLengthIsFiveJointsAndAnEnd) {
  auto spine = create_module("basic_spine", "spine", Side::center);
  EXPECT_EQ(ids_of(*spine),
            (Ids{"spine_C_1", "spine_C_2", "spine_C_3", "spine_C_4", "spine_C_5", "spine_C_end"}));
}

TEST(BasicSpine, LengthOneGivesOneJointAndAnEnd) {
  auto spine = create_module("basic_spine", "spine", Side::center, {{"length", 1}});
  EXPECT_EQ(ids_of(*spine), (Ids{"spine_C_1", "spine_C_end"}));
}

TEST(BasicSpine, LengthTwoGivesTwoJointsAndAnEnd) {
  auto spine = create_module("basic_spine", "spine", Side::center, {{"length", 2}});
  EXPECT_EQ(ids_of(*spine), (Ids{"spine_C_1", "spine_C_2", "spine_C_end"}));
}

TEST(BasicSpine, LengthSevenGivesSevenJointsAndAnEndInOneChain) {
  auto spine = create_module("basic_spine", "spine", Side::center, {{"length", 7}});
  auto chains = spine->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].ids, (Ids{"spine_C_1", "spine_C_2", "spine_C_3", "spine_C_4", "spine_C_5",
                                "spine_C_6", "spine_C_7", "spine_C_end"}));
}

TEST(BasicSpine, LengthZeroIsAnError) {
  EXPECT_THROW(create_module("basic_spine", "spine", Side::center, {{"length", 0}}), Error);
}

TEST(BasicSpine, FollowsGivenPointsOneToAJoint) {
  auto spine = create_module("basic_spine", "spine", Side::center, {{"length", 2}});
  auto placed = place(*spine, {{"points", {{0, 100, 0}, {0, 120, 2}, {0, 140, -1}}}});
  expect_near(placed.at("spine_C_1"), {0, 100, 0});
  expect_near(placed.at("spine_C_2"), {0, 120, 2});
  expect_near(placed.at("spine_C_end"), {0, 140, -1});
}

}  // namespace
}  // namespace autorig::testing

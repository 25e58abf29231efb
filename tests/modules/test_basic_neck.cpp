#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(BasicNeck, DefaultLengthIsTwoJointsAndAnEnd) {
  auto neck = create_module("basic_neck", "neck", Side::center);
  EXPECT_EQ(ids_of(*neck), (Ids{"neck_C_1", "neck_C_2", "neck_C_end"}));
}

TEST(BasicNeck, LengthOneGivesOneJointAndAnEnd) {
  auto neck = create_module("basic_neck", "neck", Side::center, {{"length", 1}});
  EXPECT_EQ(ids_of(*neck), (Ids{"neck_C_1", "neck_C_end"}));
}

TEST(BasicNeck, LengthTwoGivesTwoJointsAndAnEnd) {
  auto neck = create_module("basic_neck", "neck", Side::center, {{"length", 2}});
  EXPECT_EQ(ids_of(*neck), (Ids{"neck_C_1", "neck_C_2", "neck_C_end"}));
}

TEST(BasicNeck, LengthSevenGivesSevenJointsAndAnEndInOneChain) {
  auto neck = create_module("basic_neck", "neck", Side::center, {{"length", 7}});
  auto chains = neck->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].ids, (Ids{"neck_C_1", "neck_C_2", "neck_C_3", "neck_C_4", "neck_C_5",
                                "neck_C_6", "neck_C_7", "neck_C_end"}));
}

TEST(BasicNeck, LengthZeroIsAnError) {
  EXPECT_THROW(create_module("basic_neck", "neck", Side::center, {{"length", 0}}), Error);
}

TEST(BasicNeck, SpreadsFromTheTopOfTheSpineToTheSkull) {
  auto neck = create_module("basic_neck", "neck", Side::center);
  auto placed = place(*neck, {{"start", {0, 148, 0}}, {"end", {0, 160, 4}}});
  expect_near(placed.at("neck_C_1"), {0, 148, 0});
  expect_near(placed.at("neck_C_2"), {0, 154, 2});
  expect_near(placed.at("neck_C_end"), {0, 160, 4});
}

}  // namespace
}  // namespace autorig::testing

#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

TEST(Root, RootAndCogFormOneChain) {
  auto root = create_module("root", "root", Side::center);
  auto chains = root->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].ids, (Ids{"root_C", "root_C_cog"}));
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(root->extra_guide_keys(), (Ids{"cog"}));
}

TEST(Root, RootStaysAtTheOriginWhenOnlyTheCogIsGuided) {
  auto root = create_module("root", "root", Side::center);
  auto placed = place(*root, {{"cog", {0, 100, 2}}});
  expect_near(placed.at("root_C"), {0, 0, 0});
  expect_near(placed.at("root_C_cog"), {0, 100, 2});
}

TEST(Root, StartAndEndPlaceTheRootAndTheCog) {
  auto root = create_module("root", "root", Side::center);
  auto placed = place(*root, {{"start", {1, 0, 1}}, {"end", {1, 90, 1}}});
  expect_near(placed.at("root_C"), {1, 0, 1});
  expect_near(placed.at("root_C_cog"), {1, 90, 1});
}

TEST(Root, PerJointGuidesWinOverTheCogPoint) {
  auto root = create_module("root", "root", Side::center);
  auto placed = place(
      *root, {{"cog", {0, 100, 0}}, {"joints", {{"root_C", {0, 0, 5}}, {"cog", {0, 95, 0}}}}});
  expect_near(placed.at("root_C"), {0, 0, 5});
  expect_near(placed.at("root_C_cog"), {0, 95, 0});
}

TEST(Root, AnUnguidedCogIsAnErrorNamingIt) {
  auto root = create_module("root", "root", Side::center);
  std::string message = error_of([&] { place(*root, json::object()); });
  EXPECT_NE(message.find("root_C_cog"), std::string::npos) << message;
}

TEST(Root, HasNoOptions) {
  EXPECT_THROW(create_module("root", "root", Side::center, {{"length", 2}}), Error);
}

}  // namespace
}  // namespace autorig::testing

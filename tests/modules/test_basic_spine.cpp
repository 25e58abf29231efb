// basic_spine beyond what every basic chain type shares (test_basic_types.cpp).
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

TEST(BasicSpine, FollowsGivenPointsOneToAJoint) {
  auto spine = create_module("basic_spine", "spine", Side::center, {{"length", 2}});
  auto placed = place(*spine, {{"points", {{0, 100, 0}, {0, 120, 2}, {0, 140, -1}}}});
  expect_near(placed.at("spine_C_1"), {0, 100, 0});
  expect_near(placed.at("spine_C_2"), {0, 120, 2});
  expect_near(placed.at("spine_C_end"), {0, 140, -1});
}

}  // namespace
}  // namespace autorig::testing

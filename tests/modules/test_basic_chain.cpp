// basic_chain beyond what every basic chain type shares (test_basic_types.cpp).
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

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

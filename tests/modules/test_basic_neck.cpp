// basic_neck beyond what every basic chain type shares (test_basic_types.cpp).
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

TEST(BasicNeck, SpreadsFromTheTopOfTheSpineToTheSkull) {
  auto neck = create_module("basic_neck", "neck", Side::center);
  auto placed = place(*neck, {{"start", {0, 148, 0}}, {"end", {0, 160, 4}}});
  expect_near(placed.at("neck_C_1"), {0, 148, 0});
  expect_near(placed.at("neck_C_2"), {0, 154, 2});
  expect_near(placed.at("neck_C_end"), {0, 160, 4});
}

}  // namespace
}  // namespace autorig::testing

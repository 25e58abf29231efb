// basic_tail beyond what every basic chain type shares (test_basic_types.cpp).
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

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

// What every basic chain type shares (basic_chain, basic_finger, basic_neck, basic_spine,
// basic_tail): `length` numbered joints and an end in one chain hanging from the module's parent,
// a default length of the type's own (basic_chain has none: the rigger always gives it), and
// lengths from 1 to 1000. What a single type adds is tested in its own file.
#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

using Ids = std::vector<std::string>;

struct BasicType {
  const char* type;
  const char* name;    // the module's name in these tests
  int default_length;  // 0: the length is required
};

const BasicType kBasicTypes[] = {{"basic_chain", "strap", 0},
                                 {"basic_finger", "finger", 3},
                                 {"basic_neck", "neck", 2},
                                 {"basic_spine", "spine", 5},
                                 {"basic_tail", "tail", 8}};

// How gtest shows a parameter in its listing.
void PrintTo(const BasicType& t, std::ostream* os) {
  *os << t.type;
}

struct SideLabel {
  Side side;
  const char* label;  // the default naming's label for it
};
const SideLabel kSides[] = {{Side::left, "L"}, {Side::right, "R"}, {Side::center, "C"}};

// name_L_1 ... name_L_<length>, name_L_end.
Ids numbered_ids(const std::string& name, const std::string& side, int length) {
  Ids ids;
  for (int i = 1; i <= length; ++i) ids.push_back(name + "_" + side + "_" + std::to_string(i));
  ids.push_back(name + "_" + side + "_end");
  return ids;
}

class BasicChainType : public ::testing::TestWithParam<BasicType> {};

TEST_P(BasicChainType, LengthOneTwoThreeOrSevenGivesThatManyJointsAndAnEndInOneChain) {
  const BasicType& t = GetParam();
  for (const SideLabel& s : kSides)
    for (int length : {1, 2, 3, 7}) {
      SCOPED_TRACE(std::string(s.label) + ", length " + std::to_string(length));
      auto module = create_module(t.type, t.name, s.side, {{"length", length}});
      const Ids expected = numbered_ids(t.name, s.label, length);
      EXPECT_EQ(ids_of(*module), expected);
      auto chains = module->chains();
      ASSERT_EQ(chains.size(), 1u);
      EXPECT_EQ(chains[0].key, "");
      EXPECT_EQ(chains[0].attach, "");
      EXPECT_EQ(chains[0].ids, expected);
    }
}

TEST_P(BasicChainType, IsOneChainLabelledFromOneToTheEndHangingFromTheModulesParent) {
  const BasicType& t = GetParam();
  auto module = create_module(t.type, t.name, Side::left, {{"length", 7}}, "hand_L_wrist");
  auto chains = module->chains();
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].key, "");
  EXPECT_EQ(chains[0].attach, "");
  EXPECT_EQ(chains[0].labels, (Ids{"1", "2", "3", "4", "5", "6", "7", "end"}));
  EXPECT_EQ(module->spec().parent, "hand_L_wrist");
}

TEST_P(BasicChainType, WithoutALengthHasTheTypesDefaultOrIsAnErrorNamingTheOption) {
  const BasicType& t = GetParam();
  for (const SideLabel& s : kSides) {
    SCOPED_TRACE(s.label);
    if (t.default_length == 0) {
      std::string message = error_of([&] { create_module(t.type, t.name, s.side); });
      EXPECT_NE(message.find("length"), std::string::npos) << message;
      continue;
    }
    auto module = create_module(t.type, t.name, s.side);
    EXPECT_EQ(module->options().integer("length"), t.default_length);
    EXPECT_EQ(ids_of(*module), numbered_ids(t.name, s.label, t.default_length));
  }
}

TEST_P(BasicChainType, LengthZeroOrOverAThousandIsAnError) {
  const BasicType& t = GetParam();
  EXPECT_THROW(create_module(t.type, t.name, Side::center, {{"length", 0}}), Error);
  EXPECT_THROW(create_module(t.type, t.name, Side::center, {{"length", 1001}}), Error);
  EXPECT_NO_THROW(create_module(t.type, t.name, Side::center, {{"length", 1000}}));
}

std::string type_name(const ::testing::TestParamInfo<BasicType>& param) {
  return param.param.type;
}

INSTANTIATE_TEST_SUITE_P(EveryType, BasicChainType, ::testing::ValuesIn(kBasicTypes), type_name);

}  // namespace
}  // namespace autorig::testing

// Rules every registered module type keeps, checked on each one with its options at their
// defaults and with all of its features switched on.
#include <set>

#include "module_test_helpers.h"

namespace autorig::testing {
namespace {

// Options that switch every feature on (and the length basic_chain requires).
json busy_options(const ModuleType& type) {
  json options = json::object();
  for (const OptionSpec& option : type.options) {
    if (option.type == OptionType::boolean) options[option.name] = true;
    if (option.type == OptionType::integer) options[option.name] = std::min(3.0, option.maximum);
  }
  return options;
}

std::vector<std::unique_ptr<ModuleBase>> every_module() {
  std::vector<std::unique_ptr<ModuleBase>> out;
  for (const auto& [name, type] : ModuleRegistry::instance().types()) {
    if (!type.options.empty() && type.options[0].required())
      out.push_back(create_module(name, "part", Side::left, {{type.options[0].name, 3}}));
    else
      out.push_back(create_module(name, "part", Side::left));
    out.push_back(create_module(name, "part", Side::left, busy_options(type)));
  }
  return out;
}

TEST(EveryModule, TheProjectsModuleTypesAreRegistered) {
  std::vector<std::string> names = ModuleRegistry::instance().names();
  for (const char* type :
       {"basic_chain", "basic_finger", "basic_spine", "basic_neck", "basic_tail", "human_arm",
        "human_leg", "hand", "head", "root", "claw", "quadruped_leg"})
    EXPECT_NE(std::find(names.begin(), names.end(), type), names.end()) << type;
}

TEST(EveryModule, HelpIsOneLineForTheTypeAndEachOption) {
  for (const auto& [name, type] : ModuleRegistry::instance().types()) {
    EXPECT_FALSE(type.help.empty()) << name;
    EXPECT_EQ(type.help.find('\n'), std::string::npos) << name;
    for (const OptionSpec& option : type.options) {
      EXPECT_FALSE(option.help.empty()) << name << "." << option.name;
      EXPECT_EQ(option.help.find('\n'), std::string::npos) << name << "." << option.name;
    }
  }
}

TEST(EveryModule, EachJointIsInExactlyOneChainAndHasAUniqueId) {
  for (const auto& module : every_module()) {
    std::set<std::string> seen;
    for (const ChainDef& chain : module->chains()) {
      EXPECT_FALSE(chain.ids.empty()) << module->type();
      EXPECT_EQ(chain.ids.size(), chain.labels.size()) << module->type();
      for (const std::string& id : chain.ids)
        EXPECT_TRUE(seen.insert(id).second) << module->type() << ": " << id;
    }
  }
}

// "joints" guides name a joint by its label, looked up in one map per module.
TEST(EveryModule, LabelsAreUniqueWithinAModule) {
  for (const auto& module : every_module()) {
    std::set<std::string> seen;
    for (const ChainDef& chain : module->chains())
      for (const std::string& label : chain.labels)
        EXPECT_TRUE(seen.insert(label).second) << module->type() << ": label '" << label << "'";
  }
}

TEST(EveryModule, ChainsHangFromTheParentOrFromAnEarlierChain) {
  for (const auto& module : every_module()) {
    std::set<std::string> earlier;
    for (const ChainDef& chain : module->chains()) {
      if (!chain.attach.empty()) {
        EXPECT_TRUE(earlier.count(chain.attach))
            << module->type() << ": chain '" << chain.key << "' hangs from " << chain.attach;
      }
      earlier.insert(chain.ids.begin(), chain.ids.end());
    }
  }
}

TEST(EveryModule, ABendPlaneIsThreeJointsOfItsOwnChain) {
  for (const auto& module : every_module()) {
    for (const ChainDef& chain : module->chains()) {
      if (chain.plane.empty()) continue;
      EXPECT_EQ(chain.plane.size(), 3u) << module->type();
      for (const std::string& id : chain.plane)
        EXPECT_NE(std::find(chain.ids.begin(), chain.ids.end(), id), chain.ids.end())
            << module->type() << ": " << id;
    }
  }
}

TEST(EveryModule, GuideKeysAreDistinctAndNoneIsAGuidesKeyword) {
  const std::set<std::string> keywords = {"start", "end", "points", "joints"};
  for (const auto& module : every_module()) {
    std::set<std::string> keys;
    for (const ChainDef& chain : module->chains())
      EXPECT_TRUE(keys.insert(chain.key).second) << module->type();
    for (const std::string& key : module->extra_guide_keys())
      EXPECT_TRUE(keys.insert(key).second) << module->type() << ": " << key;
    for (const std::string& key : keys)
      EXPECT_FALSE(keywords.count(key)) << module->type() << ": " << key;
  }
}

TEST(EveryModule, EveryJointCanBePlacedByItsFullIdAndPlaceCoversThemAll) {
  for (const auto& module : every_module()) {
    json joints = json::object();
    double x = 1;
    for (const std::string& id : ids_of(*module)) joints[id] = {x++, 2.0, 3.0};
    auto placed = place(*module, {{"joints", joints}});
    EXPECT_EQ(placed.size(), ids_of(*module).size()) << module->type();
    for (const std::string& id : ids_of(*module)) {
      if (placed.count(id)) {
        EXPECT_DOUBLE_EQ(placed.at(id).x(), joints[id][0].get<double>()) << id;
      }
    }
  }
}

}  // namespace
}  // namespace autorig::testing

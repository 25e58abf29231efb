// Small helpers shared by the module tests: a module's IDs, its guides from JSON, and checks on
// positions and errors.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "framework/error.h"
#include "framework/guides.h"
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig::testing {

using nlohmann::json;

// Every joint ID of a module, chain after chain.
inline std::vector<std::string> ids_of(const ModuleBase& module) {
  std::vector<std::string> out;
  for (const ChainDef& chain : module.chains())
    out.insert(out.end(), chain.ids.begin(), chain.ids.end());
  return out;
}

// The chain of `key`; fails the test if there is none.
inline ChainDef chain_of(const ModuleBase& module, const std::string& key) {
  for (const ChainDef& chain : module.chains())
    if (chain.key == key) return chain;
  ADD_FAILURE() << "module " << module.instance_name() << " has no chain '" << key << "'";
  return {};
}

inline std::vector<std::string> chain_keys(const ModuleBase& module) {
  std::vector<std::string> out;
  for (const ChainDef& chain : module.chains()) out.push_back(chain.key);
  return out;
}

// The module's guides from a guides object, resolving labels the way a template does (the first
// chain holding a label wins; full IDs always work).
inline ModuleGuides guides_for(const ModuleBase& module, const json& guides) {
  std::map<std::string, std::string> label_to_id;
  for (const ChainDef& chain : module.chains())
    for (std::size_t i = 0; i < chain.ids.size(); ++i)
      label_to_id.emplace(chain.labels[i], chain.ids[i]);
  ModuleGuides out;
  parse_guides(guides, "test.json", "/modules/0/guides", label_to_id, out);
  return out;
}

inline std::map<std::string, Vec3> place(const ModuleBase& module, const json& guides) {
  return module.place(guides_for(module, guides));
}

// The message of the Error `f` throws, or "" (and a test failure) when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an autorig::Error";
  return "";
}

inline void expect_near(const Vec3& actual, const Vec3& expected, double tolerance = 1e-9) {
  EXPECT_NEAR(actual.x(), expected.x(), tolerance);
  EXPECT_NEAR(actual.y(), expected.y(), tolerance);
  EXPECT_NEAR(actual.z(), expected.z(), tolerance);
}

// The positions of `ids`, in order, from a place() result; fails the test for a missing one.
inline std::vector<Vec3> positions(const std::map<std::string, Vec3>& placed,
                                   const std::vector<std::string>& ids) {
  std::vector<Vec3> out;
  for (const std::string& id : ids) {
    auto it = placed.find(id);
    if (it == placed.end()) {
      ADD_FAILURE() << "no position for " << id;
      out.push_back(Vec3::Zero());
    } else {
      out.push_back(it->second);
    }
  }
  return out;
}

}  // namespace autorig::testing

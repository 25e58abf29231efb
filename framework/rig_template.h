// Rig templates: the JSON a rigger writes. Loading reads the file (and any template it `extends`),
// checks its form, and expands it into module specs; nothing is built yet. Every mistake throws one
// Error naming the file, the JSON pointer (line:column where the JSON itself is broken) and what
// was expected.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/json_file.h"
#include "framework/module.h"
#include "framework/naming.h"
#include "framework/orientation.h"

namespace autorig {

// The largest "count" of a module: more copies of one module than any creature has legs is surely a
// typo. The schema (configs/rig.schema.json) gives the same maximum.
constexpr int kMaxCopies = 64;

struct RigTemplate {
  std::string name;
  std::string file;  // the template's own path
  Naming naming;
  AxisConvention axes;
  std::vector<ModuleSpec> modules;  // as written (mirror twins are made by the builder)
};

RigTemplate load_template(const std::string& path);
// The same from JSON already in memory; `file` names it in errors and anchors relative `extends`.
RigTemplate load_template_json(const nlohmann::json& json, const std::string& file);

// A guides file: {"joints": {ID: [x, y, z]}, "modules": {module name: guides object}}.
struct GuideFile {
  std::string file;
  nlohmann::json joints = nlohmann::json::object();
  std::string joints_pointer = "/joints";  // "" for the plain form {ID: [x, y, z]}
  nlohmann::json modules = nlohmann::json::object();
};
GuideFile load_guides(const std::string& path);
GuideFile load_guides_json(const nlohmann::json& json, const std::string& file);

}  // namespace autorig

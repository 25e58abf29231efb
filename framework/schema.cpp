#include "framework/schema.h"

#include "framework/registry.h"
#include "framework/rig_template.h"

namespace autorig {

using nlohmann::ordered_json;

namespace {

ordered_json point_schema() {
  return {{"type", "array"},
          {"items", {{"type", "number"}}},
          {"minItems", 3},
          {"maxItems", 3},
          {"description", "a position [x, y, z]"}};
}

ordered_json line_schema() {
  return {{"type", "object"},
          {"description", "a line to spread a chain along: start and end, or a polyline"},
          {"properties",
           {{"start", {{"$ref", "#/definitions/point"}}},
            {"end", {{"$ref", "#/definitions/point"}}},
            {"points",
             {{"type", "array"}, {"items", {{"$ref", "#/definitions/point"}}}, {"minItems", 2}}}}},
          {"additionalProperties", false}};
}

ordered_json guides_schema() {
  return {{"type", "object"},
          {"description",
           "where the module's joints go: start/end or points for its main chain, a position per "
           "joint under "
           "\"joints\" (by label or ID), and lines or points for its other parts by key"},
          {"properties",
           {{"start", {{"$ref", "#/definitions/point"}}},
            {"end", {{"$ref", "#/definitions/point"}}},
            {"points",
             {{"type", "array"}, {"items", {{"$ref", "#/definitions/point"}}}, {"minItems", 2}}},
            {"joints",
             {{"type", "object"}, {"additionalProperties", {{"$ref", "#/definitions/point"}}}}}}},
          {"additionalProperties",
           {{"anyOf", {{{"$ref", "#/definitions/point"}}, {{"$ref", "#/definitions/line"}}}}}}};
}

ordered_json module_schema(const ModuleType& type) {
  ordered_json props = {
      {"type", {{"const", type.name}}},
      {"name",
       {{"type", "string"},
        {"pattern", "^[A-Za-z][A-Za-z0-9_]*$"},
        {"description", "the module's name, used in its joints' IDs"}}},
      {"side", {{"enum", {"left", "right", "center"}}, {"default", "center"}}},
      {"parent",
       {{"description",
         "the joint the module attaches to: a joint ID, \"module.joint\" (a module's name and "
         "one of its joint labels), or {\"module\", \"joint\", \"side\"}"},
        {"anyOf",
         {{{"type", "string"}},
          {{"type", "object"},
           {"properties",
            {{"module", {{"type", "string"}}},
             {"joint", {{"type", "string"}}},
             {"side", {{"enum", {"left", "right", "center"}}}}}},
           {"required", {"module"}},
           {"additionalProperties", false}}}}}},
      {"mirror",
       {{"type", "boolean"},
        {"default", false},
        {"description", "also build the opposite side's twin, mirrored across X = 0"}}},
      {"count",
       {{"type", "integer"},
        {"minimum", 1},
        {"maximum", kMaxCopies},
        {"description",
         "make this many copies of the module, named NAME1 ... NAMEN; \"guides\" may then be a "
         "list with one guides object per copy"}}},
      {"orientation", {{"$ref", "#/definitions/orientation"}}},
      {"guides",
       {{"anyOf",
         {{{"$ref", "#/definitions/guides"}},
          {{"type", "array"}, {"items", {{"$ref", "#/definitions/guides"}}}}}}}}};
  ordered_json option_props = ordered_json::object();
  ordered_json required = ordered_json::array();
  for (const OptionSpec& o : type.options) {
    ordered_json s = ordered_json::parse(o.schema().dump());
    props[o.name] = s;
    option_props[o.name] = s;
    if (o.required()) {
      // Options may sit on the module or in its "options" object.
      ordered_json either = ordered_json::array();
      for (const std::string& name : {o.name, o.unless}) {
        if (name.empty()) continue;
        either.push_back({{"required", {name}}});
        either.push_back(
            {{"required", {"options"}}, {"properties", {{"options", {{"required", {name}}}}}}});
      }
      required.push_back({{"anyOf", either}});
    }
  }
  props["options"] = {
      {"type", "object"}, {"properties", option_props}, {"additionalProperties", false}};
  ordered_json s = {{"type", "object"},
                    {"description", type.help},
                    {"properties", props},
                    {"required", {"type", "name"}},
                    {"additionalProperties", false}};
  if (!required.empty()) s["allOf"] = required;
  return s;
}

}  // namespace

ordered_json rig_template_schema() {
  const auto& types = ModuleRegistry::instance().types();
  ordered_json type_names = ordered_json::array();
  ordered_json dispatch = ordered_json::array();
  ordered_json definitions;
  definitions["point"] = point_schema();
  definitions["line"] = line_schema();
  definitions["guides"] = guides_schema();
  for (const auto& [name, type] : types) {
    type_names.push_back(name);
    definitions["module_" + name] = module_schema(type);
    dispatch.push_back(
        {{"if", {{"properties", {{"type", {{"const", name}}}}}, {"required", {"type"}}}},
         {"then", {{"$ref", "#/definitions/module_" + name}}}});
  }
  ordered_json module = {
      {"type", "object"},
      {"required", {"type", "name"}},
      {"properties",
       {{"type",
         {{"enum", type_names}, {"description", "the module type (see `autorig modules`)"}}}}},
      {"allOf", dispatch}};
  ordered_json axis = {{"enum", {"x", "y", "z", "-x", "-y", "-z"}}};
  definitions["orientation"] = {
      {"type", "object"},
      {"description",
       "which local axis aims down the bone and which points up; a module's own keys override "
       "the template's"},
      {"properties",
       {{"aim", {{"enum", axis["enum"]}, {"default", "x"}}},
        {"up", {{"enum", axis["enum"]}, {"default", "y"}}},
        {"up_vector", {{"$ref", "#/definitions/point"}}}}},
      {"additionalProperties", false}};
  ordered_json schema;
  schema["$schema"] = "http://json-schema.org/draft-07/schema#";
  schema["$id"] = "https://autorig.dev/rig.schema.json";
  schema["title"] = "autorig rig template";
  schema["description"] =
      "A character described once as modules; generated by `autorig schema` from the module "
      "declarations.";
  schema["type"] = "object";
  schema["properties"] = {
      {"$schema", {{"type", "string"}}},
      {"name", {{"type", "string"}, {"description", "the rig's name"}}},
      {"description", {{"type", "string"}}},
      {"extends",
       {{"type", "string"},
        {"description", "a template this one builds on, relative to this file"}}},
      {"remove",
       {{"type", "array"},
        {"items", {{"type", "string"}}},
        {"description", "modules of the extended template to drop, by name"}}},
      {"naming",
       {{"type", "object"},
        {"properties",
         {{"pattern", {{"type", "string"}, {"default", "{name}_{side}_{index}"}}},
          {"sides",
           {{"type", "object"},
            {"properties",
             {{"left", {{"type", "string"}, {"default", "L"}}},
              {"right", {{"type", "string"}, {"default", "R"}}},
              {"center", {{"type", "string"}, {"default", "C"}}}}},
            {"additionalProperties", false}}},
          {"end",
           {{"type", "string"},
            {"default", "end"},
            {"description", "index label of a chain's end joint"}}},
          {"padding", {{"type", "integer"}, {"minimum", 0}, {"maximum", 6}, {"default", 0}}}}},
        {"additionalProperties", false}}},
      {"orientation", {{"$ref", "#/definitions/orientation"}}},
      {"modules", {{"type", "array"}, {"items", module}}}};
  schema["additionalProperties"] = false;
  schema["definitions"] = definitions;
  return schema;
}

}  // namespace autorig

// `autorig modules [TYPE...] [--json]`: the module types the registry knows and their options, as
// each module declares them. The text form is for reading in a terminal; the JSON form is stable
// (types sorted by name, options in declaration order, fixed keys) for tools and documentation.
#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "framework/json_file.h"
#include "framework/registry.h"

namespace autorig::cli {
namespace {

struct ModulesArgs {
  std::vector<std::string> types;  // empty: all
  bool json = false;
};

bool is_integer_valued(const OptionSpec& o) {
  return o.type == OptionType::integer || o.type == OptionType::integer_list;
}

// A bound as the option's own type shows it: 1 for an integer, 0.5 for a number.
nlohmann::ordered_json bound_json(const OptionSpec& o, double value) {
  if (is_integer_valued(o) && value == std::floor(value) && std::abs(value) < 9e15)
    return static_cast<long long>(value);
  return value;
}

std::string bound_text(double value) {
  return fmt::format("{}", value);
}

// "1 to 1000", "at least 0", "one of: a, b" or "" when anything goes.
std::string range_text(const OptionSpec& o) {
  if (!o.choices.empty()) return fmt::format("one of: {}", fmt::join(o.choices, ", "));
  bool low = std::isfinite(o.minimum), high = std::isfinite(o.maximum);
  if (low && high) return bound_text(o.minimum) + " to " + bound_text(o.maximum);
  if (low) return "at least " + bound_text(o.minimum);
  if (high) return "at most " + bound_text(o.maximum);
  return "";
}

std::vector<const ModuleType*> selected_types(const ModulesArgs& args) {
  const ModuleRegistry& registry = ModuleRegistry::instance();
  std::vector<const ModuleType*> out;
  if (args.types.empty()) {
    for (const auto& [name, type] : registry.types()) out.push_back(&type);
    return out;
  }
  for (const std::string& name : args.types) {
    const ModuleType* type = registry.find(name);
    if (type == nullptr) {
      std::string hint = closest(name, registry.names());
      throw UsageError(fmt::format("unknown module type '{}'{}; see 'autorig modules' for the list",
                                   name, hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    if (std::find(out.begin(), out.end(), type) == out.end()) out.push_back(type);
  }
  return out;
}

std::string modules_text(const std::vector<const ModuleType*>& types) {
  std::string out;
  if (types.size() > 1)
    out += fmt::format(
        "{} module types. Every module also takes type, name, side, parent, mirror, count,\n"
        "orientation and guides (see docs/templates.md); the options below go at module level or\n"
        "under \"options\".\n\n",
        types.size());
  for (const ModuleType* type : types) {
    out += fmt::format("{}\n    {}\n", type->name, type->help);
    if (type->options.empty()) {
      out += "    (no options)\n\n";
      continue;
    }
    std::size_t width = 0;
    for (const OptionSpec& o : type->options) width = std::max(width, o.name.size());
    for (const OptionSpec& o : type->options) {
      std::string facts = option_type_name(o.type);
      facts += o.required() ? ", required" : ", default " + o.default_value.dump();
      std::string range = range_text(o);
      if (!range.empty()) facts += ", " + range;
      out += fmt::format("    {:<{}}  {}\n", o.name, width, facts);
      out += fmt::format("    {:<{}}  {}\n", "", width, o.help);
    }
    out += "\n";
  }
  return out;
}

std::string modules_json(const std::vector<const ModuleType*>& types) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ModuleType* type : types) {
    nlohmann::ordered_json options = nlohmann::ordered_json::array();
    for (const OptionSpec& o : type->options) {
      nlohmann::ordered_json option;
      option["name"] = o.name;
      option["type"] = option_type_name(o.type);
      option["required"] = o.required();
      if (!o.required()) option["default"] = o.default_value;
      if (std::isfinite(o.minimum)) option["minimum"] = bound_json(o, o.minimum);
      if (std::isfinite(o.maximum)) option["maximum"] = bound_json(o, o.maximum);
      if (!o.choices.empty()) option["choices"] = o.choices;
      option["help"] = o.help;
      options.push_back(std::move(option));
    }
    nlohmann::ordered_json entry;
    entry["type"] = type->name;
    entry["help"] = type->help;
    entry["options"] = std::move(options);
    list.push_back(std::move(entry));
  }
  nlohmann::ordered_json doc;
  doc["modules"] = std::move(list);
  return json_file_text(doc);
}

int run_modules(const ModulesArgs& args) {
  std::vector<const ModuleType*> types = selected_types(args);
  print(args.json ? modules_json(types) : modules_text(types));
  return exit_ok;
}

}  // namespace

void add_modules_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<ModulesArgs>();
  CLI::App* sub = app.add_subcommand("modules", "List the module types and their options");
  sub->add_option("TYPE", args->types, "Only these module types (default: all)");
  sub->add_flag("--json", args->json, "Print a JSON document instead of text");
  sub->callback([args, &action] { action = [args] { return run_modules(*args); }; });
}

}  // namespace autorig::cli

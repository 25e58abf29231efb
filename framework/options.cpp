#include "framework/options.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "framework/error.h"

namespace autorig {

using nlohmann::json;

const char* option_type_name(OptionType type) {
  switch (type) {
    case OptionType::integer:
      return "integer";
    case OptionType::number:
      return "number";
    case OptionType::boolean:
      return "boolean";
    case OptionType::string:
      return "string";
    case OptionType::string_list:
      return "list of strings";
    case OptionType::integer_list:
      return "list of integers";
  }
  return "?";
}

namespace {

json range_schema(json s, double minimum, double maximum) {
  if (std::isfinite(minimum)) s["minimum"] = minimum;
  if (std::isfinite(maximum)) s["maximum"] = maximum;
  return s;
}

json item_schema(const OptionSpec& o, const char* type) {
  json s = {{"type", type}};
  if (std::string(type) == "string") {
    if (!o.choices.empty()) s["enum"] = o.choices;
    return s;
  }
  return range_schema(s, o.minimum, o.maximum);
}

std::string range_text(const OptionSpec& o, const char* what) {
  if (std::isfinite(o.minimum) && std::isfinite(o.maximum))
    return fmt::format("{} from {} to {}", what, o.minimum, o.maximum);
  if (std::isfinite(o.minimum)) return fmt::format("{} of at least {}", what, o.minimum);
  if (std::isfinite(o.maximum)) return fmt::format("{} of at most {}", what, o.maximum);
  return what;
}

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

// Checks one scalar against the option; returns "" when fine, else what was expected.
std::string check_scalar(const OptionSpec& o, OptionType type, const json& v) {
  switch (type) {
    case OptionType::integer:
    case OptionType::integer_list: {
      bool is_int =
          v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                    v.get<double>() == std::floor(v.get<double>()));
      std::string expected = range_text(o, "an integer");
      if (!is_int) return expected;
      if (std::abs(v.get<double>()) > 2147483647.0) return expected;
      double d = v.get<double>();
      if (d < o.minimum || d > o.maximum) return expected;
      return "";
    }
    case OptionType::number: {
      std::string expected = range_text(o, "a number");
      if (!v.is_number() || !std::isfinite(v.get<double>())) return expected;
      double d = v.get<double>();
      if (d < o.minimum || d > o.maximum) return expected;
      return "";
    }
    case OptionType::boolean:
      return v.is_boolean() ? "" : "true or false";
    case OptionType::string:
    case OptionType::string_list: {
      std::string expected = "a string";
      if (!o.choices.empty()) expected = "one of " + fmt::format("{}", fmt::join(o.choices, ", "));
      if (!v.is_string()) return expected;
      if (!o.choices.empty() &&
          std::find(o.choices.begin(), o.choices.end(), v.get<std::string>()) == o.choices.end())
        return expected;
      return "";
    }
  }
  return "a valid value";
}

}  // namespace

json OptionSpec::schema() const {
  json s;
  switch (type) {
    case OptionType::integer:
      s = item_schema(*this, "integer");
      break;
    case OptionType::number:
      s = item_schema(*this, "number");
      break;
    case OptionType::boolean:
      s = {{"type", "boolean"}};
      break;
    case OptionType::string:
      s = item_schema(*this, "string");
      break;
    case OptionType::string_list:
      s = {{"type", "array"}, {"items", item_schema(*this, "string")}};
      break;
    case OptionType::integer_list:
      s = {{"type", "array"}, {"items", item_schema(*this, "integer")}};
      break;
  }
  s["description"] = help;
  if (!default_value.is_null()) s["default"] = default_value;
  return s;
}

namespace {

// One declaration; the builders below differ only in its type and what bounds it.
OptionSpec declaration(std::string name, OptionType type, json default_value, std::string help) {
  OptionSpec o;
  o.name = std::move(name);
  o.type = type;
  o.default_value = std::move(default_value);
  o.help = std::move(help);
  return o;
}

OptionSpec bounded(OptionSpec o, double minimum, double maximum) {
  o.minimum = minimum;
  o.maximum = maximum;
  return o;
}

OptionSpec with_choices(OptionSpec o, std::vector<std::string> choices) {
  o.choices = std::move(choices);
  return o;
}

}  // namespace

OptionSpec integer_option(std::string name, json default_value, std::string help, double minimum,
                          double maximum) {
  return bounded(
      declaration(std::move(name), OptionType::integer, std::move(default_value), std::move(help)),
      minimum, maximum);
}

OptionSpec boolean_option(std::string name, bool default_value, std::string help) {
  return declaration(std::move(name), OptionType::boolean, default_value, std::move(help));
}

OptionSpec number_option(std::string name, json default_value, std::string help, double minimum,
                         double maximum) {
  return bounded(
      declaration(std::move(name), OptionType::number, std::move(default_value), std::move(help)),
      minimum, maximum);
}

OptionSpec string_option(std::string name, json default_value, std::string help,
                         std::vector<std::string> choices) {
  return with_choices(
      declaration(std::move(name), OptionType::string, std::move(default_value), std::move(help)),
      std::move(choices));
}

OptionSpec string_list_option(std::string name, json default_value, std::string help,
                              std::vector<std::string> choices) {
  return with_choices(declaration(std::move(name), OptionType::string_list,
                                  std::move(default_value), std::move(help)),
                      std::move(choices));
}

OptionSpec integer_list_option(std::string name, json default_value, std::string help,
                               double minimum, double maximum) {
  return bounded(declaration(std::move(name), OptionType::integer_list, std::move(default_value),
                             std::move(help)),
                 minimum, maximum);
}

const json& Options::raw(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("option '" + name + "' was never declared");
  return it->second;
}

int Options::integer(const std::string& name) const {
  return static_cast<int>(raw(name).get<double>());
}
double Options::number(const std::string& name) const {
  return raw(name).get<double>();
}
bool Options::boolean(const std::string& name) const {
  return raw(name).get<bool>();
}
std::string Options::string(const std::string& name) const {
  return raw(name).get<std::string>();
}
std::vector<std::string> Options::strings(const std::string& name) const {
  return raw(name).get<std::vector<std::string>>();
}
std::vector<int> Options::integers(const std::string& name) const {
  std::vector<int> out;
  for (const json& v : raw(name)) out.push_back(static_cast<int>(v.get<double>()));
  return out;
}

Options parse_options(const std::vector<OptionSpec>& specs,
                      const std::map<std::string, json>& given,
                      const std::map<std::string, std::string>& pointers, const std::string& file,
                      const std::string& module_pointer, const std::string& module_type) {
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  for (const auto& [name, value] : given) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    std::string hint = closest(name, names);
    std::string known =
        names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
    throw Error(
        file, pointers.at(name),
        fmt::format("'{}' is not an option of module type '{}'{}; its options are: {}", name,
                    module_type, hint.empty() ? "" : " (did you mean '" + hint + "'?)", known));
  }
  std::map<std::string, json> values;
  for (const OptionSpec& spec : specs) {
    auto it = given.find(spec.name);
    if (it == given.end()) {
      if (spec.required() && !spec.unless.empty() && given.count(spec.unless)) {
        values[spec.name] = nullptr;
        continue;
      }
      if (spec.required())
        throw Error(file, module_pointer,
                    fmt::format("missing option '{}' ({}): {}; module type '{}' requires it",
                                spec.name, option_type_name(spec.type), spec.help, module_type));
      values[spec.name] = spec.default_value;
      continue;
    }
    const json& v = it->second;
    const std::string& where = pointers.at(spec.name);
    bool is_list = spec.type == OptionType::string_list || spec.type == OptionType::integer_list;
    if (is_list) {
      if (!v.is_array())
        throw Error(file, where,
                    fmt::format("option '{}' expects a {}, got {}", spec.name,
                                option_type_name(spec.type), shown(v)));
      for (std::size_t i = 0; i < v.size(); ++i) {
        std::string expected = check_scalar(spec, spec.type, v[i]);
        if (!expected.empty())
          throw Error(file, where + "/" + std::to_string(i),
                      fmt::format("each item of '{}' must be {}, got {}", spec.name, expected,
                                  shown(v[i])));
      }
    } else {
      std::string expected = check_scalar(spec, spec.type, v);
      if (!expected.empty())
        throw Error(file, where,
                    fmt::format("option '{}' expects {}, got {}", spec.name, expected, shown(v)));
    }
    values[spec.name] = v;
  }
  std::set<std::string> given_names;
  for (const auto& [name, value] : given) given_names.insert(name);
  return Options(std::move(values), std::move(given_names));
}

}  // namespace autorig

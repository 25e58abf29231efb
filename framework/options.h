// Module options, declared once per module type: name, type, default and one line of help. The
// same declaration parses and validates a template's values, prints `autorig modules` and writes
// the JSON Schema; nothing else lists the options again.
#pragma once

#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/closest_word.h"

namespace autorig {

enum class OptionType { integer, number, boolean, string, string_list, integer_list };

const char* option_type_name(OptionType type);  // "integer", "number", ...

struct OptionSpec {
  std::string name;
  OptionType type = OptionType::integer;
  nlohmann::json default_value;  // null: the option is required
  std::string help;
  double minimum = -std::numeric_limits<double>::infinity();  // integer, number, and list items
  double maximum = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // allowed strings (string and string_list); empty: any
  // For a required option: another option that, when given, makes this one optional (a chain's
  // length is required unless its joints are named). Its value is then null.
  std::string unless;

  bool required() const { return default_value.is_null(); }
  // This option's JSON Schema fragment.
  nlohmann::json schema() const;
};

// Builders that keep declarations one line each.
OptionSpec integer_option(std::string name, nlohmann::json default_value, std::string help,
                          double minimum, double maximum);
OptionSpec boolean_option(std::string name, bool default_value, std::string help);
OptionSpec number_option(std::string name, nlohmann::json default_value, std::string help,
                         double minimum = -std::numeric_limits<double>::infinity(),
                         double maximum = std::numeric_limits<double>::infinity());
OptionSpec string_option(std::string name, nlohmann::json default_value, std::string help,
                         std::vector<std::string> choices = {});
OptionSpec string_list_option(std::string name, nlohmann::json default_value, std::string help,
                              std::vector<std::string> choices = {});
OptionSpec integer_list_option(std::string name, nlohmann::json default_value, std::string help,
                               double minimum, double maximum);

// Validated option values: every declared option is present (given or defaulted).
class Options {
 public:
  Options() = default;
  explicit Options(std::map<std::string, nlohmann::json> values, std::set<std::string> given = {})
      : values_(std::move(values)), given_(std::move(given)) {}

  int integer(const std::string& name) const;
  double number(const std::string& name) const;
  bool boolean(const std::string& name) const;
  std::string string(const std::string& name) const;
  std::vector<std::string> strings(const std::string& name) const;
  std::vector<int> integers(const std::string& name) const;
  const nlohmann::json& raw(const std::string& name) const;
  const std::map<std::string, nlohmann::json>& values() const { return values_; }
  // Whether the template gave the option (rather than it taking its default).
  bool given(const std::string& name) const { return given_.count(name) > 0; }

 private:
  std::map<std::string, nlohmann::json> values_;
  std::set<std::string> given_;
};

// Checks `given` (option name -> value, each found at `pointers[name]`) against the declaration and
// fills in defaults. Throws Error for an unknown option (with the closest known name), a missing
// required one, a wrong type or a value out of range.
Options parse_options(const std::vector<OptionSpec>& specs,
                      const std::map<std::string, nlohmann::json>& given,
                      const std::map<std::string, std::string>& pointers, const std::string& file,
                      const std::string& module_pointer, const std::string& module_type);

}  // namespace autorig

// The input limits of framework/error.h (docs/architecture.md, "Input limits") and the checks
// behind them: JSON nested too deep, over-long names, patterns and paths, text that is not UTF-8;
// and the hand-written scans that replaced std::regex in rig_template.cpp, which must accept
// exactly what the regular expressions accepted and say the same.
#include <chrono>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/error.h"
#include "framework/input_limits.h"
#include "framework/json_file.h"
#include "framework/rig_template.h"

namespace autorig {
namespace {

std::string nested(int depth, const std::string& inside = "") {
  return std::string(static_cast<std::size_t>(depth), '[') + inside +
         std::string(static_cast<std::size_t>(depth), ']');
}

// The error `text` gives as JSON, or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_json_text(text, "t.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(InputLimits, JsonNestedToTheLimitParsesAndOneLevelMoreIsAnErrorAtItsBracket) {
  EXPECT_EQ(parse_error(nested(max_json_depth)), "");
  const std::string error = parse_error("{\"a\":\n  " + nested(max_json_depth) + "}");
  EXPECT_NE(error.find("t.json:2:" + std::to_string(3 + max_json_depth - 1) + ": invalid JSON"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("deeper than 128 levels"), std::string::npos) << error;
}

TEST(InputLimits, JsonNestedAHundredThousandLevelsIsAnErrorNotACrash) {
  const std::string error = parse_error("{\"modules\": " + nested(100000) + "}");
  EXPECT_NE(error.find("t.json:1:"), std::string::npos) << error.substr(0, 200);
  EXPECT_NE(error.find("deeper than"), std::string::npos) << error.substr(0, 200);
}

TEST(InputLimits, BracketsInsideStringsDoNotCountTowardsTheDepth) {
  const std::string brackets(1000, '[');
  EXPECT_EQ(parse_error("{\"a\": \"" + brackets + "\"}"), "");
  EXPECT_EQ(parse_error("{\"a\": \"\\\"" + brackets + "\\\\\", \"b\": 1}"), "");
  EXPECT_NE(parse_error("{\"a\": \"\\\\\", \"b\": " + nested(200) + "}"), "")
      << "an escaped backslash ends before the quote, which closes the string";
}

TEST(InputLimits, ANumberBeyondADoubleIsAnErrorAtItsLine) {
  const std::string error = parse_error("{\n\"a\": [1, -1e999]}");
  EXPECT_NE(error.find("t.json:2:"), std::string::npos) << error;
  EXPECT_NE(error.find("-1e999 is too large"), std::string::npos) << error;
}

TEST(InputLimits, InvalidUtf8BecomesReplacementCharactersAndValidTextIsKept) {
  const std::string valid = "hip \xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA6\xB4 end";
  EXPECT_EQ(valid_utf8(valid), valid);
  EXPECT_EQ(valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(valid_utf8("h\xFF\xFEp"), "h" + fffd + fffd + "p");
  EXPECT_EQ(valid_utf8("\xC0\xAF"), fffd + fffd);                        // an overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), fffd + fffd + fffd);             // a surrogate
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), fffd + fffd + fffd + fffd);  // past U+10FFFF
  EXPECT_EQ(valid_utf8("ab\xE2\x82"), "ab" + fffd + fffd);               // cut short
  EXPECT_EQ(valid_utf8("\x80x"), fffd + "x");
  EXPECT_NO_THROW(nlohmann::json(valid_utf8("\xFF\xC3(\xE2\x28\xA1")).dump());
}

TEST(InputLimits, PathsAndNamesInThemHaveTheSystemsLimits) {
  EXPECT_NO_THROW(check_path_length("configs/" + std::string(max_path_component_bytes, 'a')));
  try {
    check_path_length("configs/" + std::string(max_path_component_bytes + 1, 'a') + "/x.json");
    FAIL() << "no error for a name of 256 bytes";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("a name in the path is 256 bytes long"), std::string::npos)
        << e.what();
  }
  std::string deep;
  while (deep.size() <= max_path_bytes) deep += "folder/";
  try {
    check_path_length(deep);
    FAIL() << "no error for a path of " << deep.size() << " bytes";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("bytes long; a path is at most 4095"), std::string::npos)
        << e.what();
    EXPECT_LT(e.file().size(), 100u) << "the file is shortened in the message";
  }
}

// The template with one root module named `name` under a naming pattern `pattern`; the error it
// gives, or "" when it loads.
std::string template_error(const std::string& name, const std::string& pattern) {
  nlohmann::json t = {{"modules", {{{"type", "root"}, {"name", name}}}}};
  if (!pattern.empty()) t["naming"] = {{"pattern", pattern}};
  try {
    load_template_json(t, "t.json");
  } catch (const Error& e) {
    return e.pointer() + ": " + e.message();
  }
  return "";
}

TEST(InputLimits, ModuleNamesAreTheSameLanguageAsTheRegularExpressionWas) {
  const std::regex old("[A-Za-z][A-Za-z0-9_]*");
  const std::vector<std::string> names = {
      "a",   "Z",   "arm", "arm_L2",   "a_",        "A9_b", "",    "1a", "_a",
      "a-b", "a b", "a.b", "\xC3\xA9", "a\xC3\xA9", "a\n",  "[a]", "a{", "zZ09__"};
  for (const std::string& name : names) {
    const std::string error = template_error(name, "");
    const bool accepted = error.find("/modules/0/name") == std::string::npos;
    EXPECT_EQ(accepted, std::regex_match(name, old)) << "'" << name << "': " << error;
    if (!accepted) {
      EXPECT_EQ(error,
                "/modules/0/name: expected a name of letters, digits and underscores "
                "starting with a letter, got \"" +
                    name + "\"");
    }
  }
}

TEST(InputLimits, NamingPatternFieldsAreFoundAsTheRegularExpressionFoundThem) {
  const std::regex field("\\{([^}]*)\\}");
  const std::vector<std::string> patterns = {
      "{name}_{side}_{index}", "{name}{index}",       "{name}{index}{foo}", "{a{name}{index}",
      "{name}{index}{",        "}{name}{index}",      "{{name}}{index}",    "{}{name}{index}",
      "{name}{index}{ side}",  "x{name}y{index}z{q}", "{name}{index}{{",    "{name}}{index}{}}"};
  for (const std::string& pattern : patterns) {
    std::string expected;
    for (auto it = std::sregex_iterator(pattern.begin(), pattern.end(), field);
         it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[1];
      if (name != "name" && name != "side" && name != "index") {
        expected = "/naming/pattern: unknown field '{" + name +
                   "}' in the naming pattern; the fields are {name}, {side} and {index}";
        break;
      }
    }
    const std::string error = template_error("root", pattern);
    if (expected.empty()) {
      EXPECT_EQ(error.find("unknown field"), std::string::npos) << pattern << ": " << error;
    } else {
      EXPECT_EQ(error, expected) << pattern;
    }
  }
}

TEST(InputLimits, AHundredThousandCharacterModuleNameOrPatternIsRefusedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(template_error(std::string(100000, 'a'), ""),
            "/modules/0/name: the module name is 100000 bytes long; a name is at most 255");
  EXPECT_EQ(template_error("root", "{name}{index}" + std::string(100000, '_')),
            "/naming/pattern: the naming pattern is 100013 bytes long; a pattern is at most 255");
  EXPECT_EQ(template_error("root", "{" + std::string(100000, 'x') + "}"),
            "/naming/pattern: the naming pattern is 100002 bytes long; a pattern is at most 255");
  EXPECT_EQ(template_error(std::string(max_name_bytes, 'a'), ""), "");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

}  // namespace
}  // namespace autorig

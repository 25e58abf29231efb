// JSON read for a user: a syntax error becomes one Error naming the file and the line:column of the
// offending token (nlohmann points past it), an empty file says so, a number too large for a
// double is named, and arrays and objects nested deeper than max_json_depth are refused before
// anything recursive (a copy, a dump, a comparison) could run out of stack on them. Templates,
// guides, skeleton files, overrides and glTF documents are all read through it.
//
// JSON written for a user goes through json_text: a string that is not UTF-8 (a file name of
// other bytes, an FBX joint name) is written with U+FFFD in place of its bad bytes instead of
// ending the run.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "framework/error.h"
#include "framework/input_limits.h"

namespace autorig {

// Reads a JSON file, turning a syntax error into an Error with line:column.
nlohmann::json read_json_file(const std::string& path);
// Parses JSON text the same way (for strings handed in by bridges and tests).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

// Throws an Error at the line:column of the first '[' or '{' that opens level
// max_json_depth + 1; brackets inside strings do not count. Linear, with no recursion.
void check_json_depth(std::string_view text, const std::string& file);

// The Error for nlohmann's out_of_range on parsing (a number like 1e999, too large for a double),
// at the line:column of the literal in `text`; `what` opens the message ("invalid JSON").
Error number_too_large(const nlohmann::json::out_of_range& e, std::string_view text,
                       const std::string& file, const std::string& what);

// `value` as text, `indent` spaces a level (-1: one line), bytes that are not UTF-8 replaced by
// U+FFFD. No newline is added.
template <class Json>
std::string json_text(const Json& value, int indent) {
  return value.dump(indent, ' ', false, Json::error_handler_t::replace);
}
// A JSON file autorig writes: two-space indents and a newline at the end.
template <class Json>
std::string json_file_text(const Json& value) {
  return json_text(value, 2) + "\n";
}

}  // namespace autorig

// JSON read for a user: a syntax error becomes one Error naming the file and the line:column of the
// offending token (nlohmann points past it), an empty file says so, and a number too large for a
// double is named. Templates, guides, skeleton files and overrides are all read through it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace autorig {

// Reads a JSON file, turning a syntax error into an Error with line:column.
nlohmann::json read_json_file(const std::string& path);
// Parses JSON text the same way (for strings handed in by bridges and tests).
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

}  // namespace autorig

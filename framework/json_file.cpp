#include "framework/json_file.h"

#include <cctype>

#include "framework/error.h"
#include "framework/file_io.h"

namespace autorig {

using nlohmann::json;

json parse_json_text(const std::string& text, const std::string& file) {
  check_json_depth(text, file);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    int line = 0, column = 0;
    std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    // nlohmann stops at the end of the offending token; point at its start instead.
    if (offset < text.size() && text[offset] == '"') {
      std::size_t open = offset;
      while (open > 0) {
        --open;
        if (text[open] == '"' && (open == 0 || text[open - 1] != '\\')) break;
        if (text[open] == '\n') {
          open = offset;
          break;
        }
      }
      offset = open;
    } else {
      auto token = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
      };
      while (offset > 0 && offset < text.size() && token(text[offset]) && token(text[offset - 1]))
        --offset;
    }
    line_column(text, offset, line, column);
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line 4, column 7: syntax
    // error while parsing ... - unexpected '}'; expected ':'"; keep what follows the position.
    std::string what = e.what();
    std::size_t cut = what.find(": ", what.find("column"));
    std::string detail = cut == std::string::npos ? what : what.substr(cut + 2);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) detail = "the file is empty";
    throw Error(file, "", "invalid JSON: " + detail, line, column);
  } catch (const json::out_of_range& e) {
    throw number_too_large(e, text, file, "invalid JSON");
  }
}

void check_json_depth(std::string_view text, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character, a quote or not, is part of the string
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth <= max_json_depth) continue;
      int line = 0, column = 0;
      line_column(text, i, line, column);
      throw Error(file, "",
                  "invalid JSON: arrays and objects nest deeper than " +
                      std::to_string(max_json_depth) + " levels here, the most autorig reads",
                  line, column);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

Error number_too_large(const json::out_of_range& e, std::string_view text, const std::string& file,
                       const std::string& what) {
  // nlohmann gives no position ("number overflow parsing '1e999'"), so find the literal.
  std::string message = e.what();
  std::size_t q1 = message.find('\''), q2 = message.rfind('\'');
  std::string literal =
      q1 != std::string::npos && q2 > q1 ? message.substr(q1 + 1, q2 - q1 - 1) : "";
  int line = 0, column = 0;
  std::size_t at = literal.empty() ? std::string::npos : text.find(literal);
  if (at != std::string::npos) line_column(text, at, line, column);
  return Error(file, "",
               what + ": the number " + literal + " is too large (beyond a double's range)", line,
               column);
}

json read_json_file(const std::string& path) {
  return parse_json_text(read_file(path), path);
}

}  // namespace autorig

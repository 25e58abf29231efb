#include "framework/json_file.h"

#include <cctype>

#include "framework/error.h"
#include "framework/file_io.h"

namespace autorig {

using nlohmann::json;

json parse_json_text(const std::string& text, const std::string& file) {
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
    // A number too large for a double (1e999): nlohmann gives no position, so find the literal.
    std::string what = e.what();
    std::size_t q1 = what.find('\''), q2 = what.rfind('\'');
    std::string literal =
        q1 != std::string::npos && q2 > q1 ? what.substr(q1 + 1, q2 - q1 - 1) : "";
    int line = 0, column = 0;
    std::size_t at = literal.empty() ? std::string::npos : text.find(literal);
    if (at != std::string::npos) line_column(text, at, line, column);
    throw Error(file, "",
                "invalid JSON: the number " + literal + " is too large to be a position or option",
                line, column);
  }
}

json read_json_file(const std::string& path) {
  return parse_json_text(read_file(path), path);
}

}  // namespace autorig

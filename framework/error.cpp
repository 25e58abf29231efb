#include "framework/error.h"

namespace autorig {
namespace {

std::string compose(const std::string& file, const std::string& pointer, const std::string& message,
                    int line, int column) {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!pointer.empty()) out += "at " + pointer + ": ";
  out += message;
  return out;
}

}  // namespace

Error::Error(std::string file, std::string pointer, std::string message, int line, int column)
    : std::runtime_error(compose(file, pointer, message, line, column)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(std::move(message)),
      line_(line),
      column_(column) {}

void line_column(std::string_view text, std::size_t offset, int& line, int& column) {
  line = 1;
  column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

}  // namespace autorig

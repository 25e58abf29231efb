// The one error type of autorig. Every failure a user can cause (a broken template, a bad guide, an
// unreadable mesh) is reported as an Error naming the file, the place inside it and what was
// expected, so that the CLI, the tests and the bridges print the same sentence.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace autorig {

class Error : public std::runtime_error {
 public:
  // `pointer` is a JSON pointer ("/modules/2/length") or any other place ("vertex 17"); empty when
  // the whole file is meant. `line`/`column` are 1-based and 0 when unknown.
  Error(std::string file, std::string pointer, std::string message, int line = 0, int column = 0);

  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& message() const { return message_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_, pointer_, message_;
  int line_, column_;
};

// An output that could not be written (a full disk, a read-only folder): not the input's fault, so
// the CLI gives it its own exit code.
class OutputError : public Error {
 public:
  using Error::Error;
};

// Turns a byte offset into a text into a 1-based line and column.
void line_column(std::string_view text, std::size_t offset, int& line, int& column);

}  // namespace autorig

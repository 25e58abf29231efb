#include "framework/input_limits.h"

#include "framework/error.h"

namespace autorig {
namespace {

// The length of the well-formed UTF-8 sequence at text[i], or 0 when there is none (RFC 3629:
// no overlong forms, no surrogates, nothing past U+10FFFF).
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size() || byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return length;
}

}  // namespace

std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD REPLACEMENT CHARACTER
      ++i;
    } else {
      out.append(text.substr(i, length));
      i += length;
    }
  }
  return out;
}

std::string shortened_path(const std::string& path) {
  if (path.size() <= max_path_bytes) return path;
  return valid_utf8(path.substr(0, 60)) + "...";
}

void check_path_length(const std::string& path) {
  if (path.size() > max_path_bytes)
    throw Error(shortened_path(path), "",
                "the path is " + std::to_string(path.size()) + " bytes long; a path is at most " +
                    std::to_string(max_path_bytes));
  for (std::size_t begin = 0; begin < path.size();) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    if (end - begin > max_path_component_bytes)
      throw Error(path, "",
                  "a name in the path is " + std::to_string(end - begin) +
                      " bytes long; a file or folder name is at most " +
                      std::to_string(max_path_component_bytes));
    begin = end + 1;
  }
}

}  // namespace autorig

#include "framework/naming.h"

#include <algorithm>

namespace autorig {

const char* side_name(Side side) {
  switch (side) {
    case Side::left:
      return "left";
    case Side::right:
      return "right";
    case Side::center:
      return "center";
  }
  return "center";
}

Side opposite(Side side) {
  if (side == Side::left) return Side::right;
  if (side == Side::right) return Side::left;
  return Side::center;
}

std::string Naming::number(int n) const {
  std::string digits = std::to_string(n);
  if (static_cast<int>(digits.size()) < padding) digits.insert(0, padding - digits.size(), '0');
  return digits;
}

namespace {

bool is_separator(char c) {
  return c == '_' || c == '-' || c == '.' || c == ' ';
}

void replace_field(std::string& text, const std::string& field, const std::string& value) {
  for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at)) {
    text.replace(at, field.size(), value);
    if (!value.empty()) {
      at += value.size();
      continue;
    }
    // An empty value must not leave a separator at either end, nor two in a row.
    bool before = at > 0 && is_separator(text[at - 1]);
    bool after = at < text.size() && is_separator(text[at]);
    if (before && (after || at == text.size())) {
      text.erase(at - 1, 1);
      --at;
    } else if (after && at == 0) {
      text.erase(at, 1);
    }
  }
}

}  // namespace

std::string Naming::format(const std::string& name, Side side, const std::string& index) const {
  std::string out = pattern;
  replace_field(out, "{name}", name);
  replace_field(out, "{side}", label(side));
  replace_field(out, "{index}", index);
  return out;
}

bool same_index_label(const std::string& a, const std::string& b) {
  auto index = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  return index(a) && index(b) && std::stoi(a) == std::stoi(b);
}

}  // namespace autorig

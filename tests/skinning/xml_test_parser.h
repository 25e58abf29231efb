// A strict little XML reader for the tests of the Maya deformerWeights writer: a prolog, elements,
// attributes in double or single quotes, the five named entities and numeric character references,
// whitespace between elements. Anything else (text content, comments, a DOCTYPE, a mismatched end
// tag, a duplicate attribute, junk after the root) throws std::runtime_error with the offset, so
// "it parses" means well-formed for this subset, independent of line layout.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace xml_test {

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;  // in document order
  std::vector<Element> children;

  bool has(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return true;
    return false;
  }
  // The attribute's value; throws when absent.
  const std::string& at(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return v;
    throw std::runtime_error("<" + name + "> has no attribute " + key);
  }
  std::vector<std::string> attribute_names() const {
    std::vector<std::string> out;
    for (const auto& [k, v] : attributes) out.push_back(k);
    return out;
  }
};

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  Element document() {
    skip_space();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      std::size_t end = s_.find("?>", i_);
      if (end == std::string::npos) fail("unterminated prolog");
      i_ = end + 2;
    }
    skip_space();
    Element root = element();
    skip_space();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML: " + what + " at offset " + std::to_string(i_));
  }
  static bool name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == ':' || c == '-' || c == '.';
  }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r'))
      ++i_;
  }
  void expect(char c) {
    if (i_ >= s_.size() || s_[i_] != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string name() {
    std::size_t start = i_;
    while (i_ < s_.size() && name_char(s_[i_])) ++i_;
    if (i_ == start) fail("expected a name");
    return s_.substr(start, i_ - start);
  }
  std::string value() {
    if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) fail("expected a quoted value");
    char quote = s_[i_++];
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated attribute value");
      char c = s_[i_];
      if (c == quote) break;
      if (c == '<') fail("'<' inside an attribute value");
      if (c == '&') {
        std::size_t end = s_.find(';', i_);
        if (end == std::string::npos) fail("unterminated entity");
        std::string entity = s_.substr(i_ + 1, end - i_ - 1);
        if (entity == "amp")
          out += '&';
        else if (entity == "lt")
          out += '<';
        else if (entity == "gt")
          out += '>';
        else if (entity == "quot")
          out += '"';
        else if (entity == "apos")
          out += '\'';
        else if (entity.size() > 1 && entity[0] == '#') {
          unsigned long code = entity[1] == 'x' ? std::stoul(entity.substr(2), nullptr, 16)
                                                : std::stoul(entity.substr(1));
          if (code > 127) fail("non-ASCII character reference (not needed by these tests)");
          out += static_cast<char>(code);
        } else
          fail("unknown entity &" + entity + ";");
        i_ = end + 1;
      } else {
        out += c;
        ++i_;
      }
    }
    ++i_;
    return out;
  }
  Element element() {
    expect('<');
    Element e;
    e.name = name();
    while (true) {
      std::size_t before = i_;
      skip_space();
      if (i_ >= s_.size()) fail("unterminated start tag");
      if (s_[i_] == '/') {
        ++i_;
        expect('>');
        return e;
      }
      if (s_[i_] == '>') {
        ++i_;
        break;
      }
      if (i_ == before) fail("expected whitespace before an attribute");
      std::string key = name();
      if (e.has(key)) fail("duplicate attribute " + key);
      skip_space();
      expect('=');
      skip_space();
      e.attributes.emplace_back(key, value());
    }
    while (true) {
      skip_space();
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e.name) fail("end tag does not match <" + e.name + ">");
        skip_space();
        expect('>');
        return e;
      }
      if (i_ < s_.size() && s_[i_] == '<' && s_.compare(i_, 4, "<!--") != 0) {
        e.children.push_back(element());
        continue;
      }
      fail("text, a comment or the end inside <" + e.name + ">");
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

inline Element parse(const std::string& text) {
  return Parser(text).document();
}

}  // namespace xml_test

// An XML document read by expat into a tree of elements, for the tests of the Maya deformerWeights
// writer. Expat decides well-formedness (the prolog, quoting, entities, matching end tags, one
// root ...); on top of it, what deformerWeights never holds is refused: text content, comments and
// a DOCTYPE. Any of these throws std::runtime_error naming the line, so "it parses" means
// well-formed, independent of line layout.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <expat.h>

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

namespace detail {

// The tree under construction: `open` holds the path from the root to the current element.
struct TreeBuilder {
  XML_Parser parser;
  Element root;
  std::vector<Element*> open;
  std::string refused;  // why a handler stopped the parser

  void refuse(const std::string& what) {
    if (refused.empty())
      refused = what + " at line " + std::to_string(XML_GetCurrentLineNumber(parser));
    XML_StopParser(parser, XML_FALSE);
  }

  static void start(void* data, const XML_Char* name, const XML_Char** attributes) {
    auto* self = static_cast<TreeBuilder*>(data);
    Element element;
    element.name = name;
    for (const XML_Char** a = attributes; *a; a += 2) element.attributes.emplace_back(a[0], a[1]);
    Element* parent = self->open.empty() ? nullptr : self->open.back();
    if (!parent) {
      self->root = std::move(element);
      self->open.push_back(&self->root);
    } else {
      parent->children.push_back(std::move(element));
      self->open.push_back(&parent->children.back());
    }
  }
  static void end(void* data, const XML_Char*) { static_cast<TreeBuilder*>(data)->open.pop_back(); }
  static void text(void* data, const XML_Char* s, int length) {
    for (int i = 0; i < length; ++i)
      if (s[i] != ' ' && s[i] != '\n' && s[i] != '\t' && s[i] != '\r')
        return static_cast<TreeBuilder*>(data)->refuse("text content");
  }
  static void comment(void* data, const XML_Char*) {
    static_cast<TreeBuilder*>(data)->refuse("a comment");
  }
  static void doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    static_cast<TreeBuilder*>(data)->refuse("a DOCTYPE");
  }
};

}  // namespace detail

inline Element parse(const std::string& text) {
  XML_Parser parser = XML_ParserCreate(nullptr);
  if (!parser) throw std::runtime_error("XML: expat could not make a parser");
  detail::TreeBuilder builder{parser, {}, {}, {}};
  XML_SetUserData(parser, &builder);
  XML_SetElementHandler(parser, detail::TreeBuilder::start, detail::TreeBuilder::end);
  XML_SetCharacterDataHandler(parser, detail::TreeBuilder::text);
  XML_SetCommentHandler(parser, detail::TreeBuilder::comment);
  XML_SetStartDoctypeDeclHandler(parser, detail::TreeBuilder::doctype);
  const bool parsed =
      XML_Parse(parser, text.data(), static_cast<int>(text.size()), XML_TRUE) == XML_STATUS_OK;
  std::string error = builder.refused;
  if (!parsed && error.empty())
    error = std::string(XML_ErrorString(XML_GetErrorCode(parser))) + " at line " +
            std::to_string(XML_GetCurrentLineNumber(parser));
  XML_ParserFree(parser);
  if (!error.empty()) throw std::runtime_error("XML: " + error);
  return std::move(builder.root);
}

}  // namespace xml_test

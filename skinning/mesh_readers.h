// Internal to skinning/: the per-format mesh readers behind read_mesh (mesh_io.h), the small
// text-scanning helpers they share, and the MeshBuilder they fill. Each reader keeps the file's
// vertices in the file's order and count and throws Error naming the file and the line (or element)
// on a malformed file; read_mesh runs check_mesh on the result.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/error.h"
#include "skinning/mesh.h"

namespace autorig::mesh_readers {

Mesh read_obj(const std::string& path, std::string_view text);
Mesh read_off(const std::string& path, std::string_view text);
Mesh read_stl(const std::string& path, std::string_view bytes);
Mesh read_ply(const std::string& path, std::string_view bytes);

// Walks a text line by line ("\n", "\r\n" or "\r" endings), counting lines from 1.
class LineScanner {
 public:
  explicit LineScanner(std::string_view text) : text_(text) {}
  // The next line without its ending; false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end;
    if (pos_ < text_.size() && text_[pos_] == '\r') {
      ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    } else if (pos_ < text_.size()) {
      ++pos_;  // '\n'
    }
    ++line_number_;
    return true;
  }
  int line_number() const { return line_number_; }
  std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r' || c == '\n';
}

// Splits the next whitespace-separated token off the front of `rest`; false when none is left.
inline bool next_token(std::string_view& rest, std::string_view& token) {
  std::size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  if (i == rest.size()) {
    rest = {};
    return false;
  }
  std::size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  token = rest.substr(i, j - i);
  rest = rest.substr(j);
  return true;
}

// The whole token as a number ("nan" and "inf" parse; check finiteness separately).
inline bool parse_number(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

inline bool parse_number(std::string_view token, float& value) {
  double d = 0;
  if (!parse_number(token, d)) return false;
  value = static_cast<float>(d);
  return true;
}

inline bool parse_integer(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

// 1-based column of `token` inside `line` (both views into the same text).
inline int column_of(std::string_view line, std::string_view token) {
  return static_cast<int>(token.data() - line.data()) + 1;
}

// A line without a trailing '#' comment.
inline std::string_view strip_comment(std::string_view line) {
  std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// A Mesh as a reader fills it, in the file's order: vertices (with the number of the object each
// belongs to, for formats that have objects) and faces of any size, each ended by end_face().
class MeshBuilder {
 public:
  explicit MeshBuilder(const std::string& path) {
    mesh_.file = path;
    mesh_.face_start.push_back(0);
  }
  void reserve_vertices(std::size_t count) { mesh_.positions.reserve(count); }
  void reserve_faces(std::size_t count, std::size_t indices = 0) {
    mesh_.face_start.reserve(count + 1);
    mesh_.face_vertices.reserve(indices);
  }
  void add_vertex(const Vec3f& position) { mesh_.positions.push_back(position); }
  void add_vertex(const Vec3f& position, std::uint32_t object) {
    mesh_.positions.push_back(position);
    object_of_vertex_.push_back(object);
  }
  void add_index(std::uint32_t vertex) { mesh_.face_vertices.push_back(vertex); }
  void end_face() {
    mesh_.face_start.push_back(static_cast<std::uint32_t>(mesh_.face_vertices.size()));
  }
  std::size_t vertex_count() const { return mesh_.positions.size(); }
  std::size_t face_count() const { return mesh_.face_start.size() - 1; }
  // Indices added since the last end_face().
  std::size_t open_face_size() const {
    return mesh_.face_vertices.size() - mesh_.face_start.back();
  }

  // The mesh; the vertices' objects only with `keep_objects` (else the file is one object).
  Mesh finish(bool keep_objects) {
    if (keep_objects) mesh_.object = std::move(object_of_vertex_);
    if (mesh_.face_start.size() == 1) mesh_.face_start.clear();
    return std::move(mesh_);
  }

 private:
  Mesh mesh_;
  std::vector<std::uint32_t> object_of_vertex_;
};

// Reads three numbers ("x y z") off the front of `rest`; false when fewer are left. A token that
// is not a number is an Error at its place in `line`.
bool read_xyz(std::string_view& rest, Vec3f& xyz, const std::string& path, std::string_view line,
              int line_number);

}  // namespace autorig::mesh_readers

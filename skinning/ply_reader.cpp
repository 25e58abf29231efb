// PLY (ASCII, binary little and big endian), read here in one pass: the header is parsed, then
// the body walked element by element against it, keeping the vertices' x, y and z (of any scalar
// type) and the faces' vertex lists (the first list property named vertex_indices or
// vertex_index, of any count and index type) in the file's order and count, and skipping every
// other property and element. Nothing is built from the faces, so no face is refused and no
// vertex duplicated (mesh_io.cpp says why that matters). A wrong magic, a truncated body, a bad
// ASCII number or a negative vertex index is an Error naming the element and the line. Float
// positions are rounded to float as written (strtof's nearest float, not through double); face
// indices must be of an integer type.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

namespace {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

// A PLY scalar type.
struct PlyScalar {
  int size = 0;          // bytes of one (binary) value
  bool integer = false;  // an integer type (its ASCII values must be whole numbers)
  bool is_signed = false;
};

// What the reader keeps of a property.
enum class PlyRole { skip, x, y, z, face_vertices };

struct PlyProperty {
  std::string name;
  PlyScalar value;  // the value's type, or a list's items' type
  bool list = false;
  PlyScalar count;  // a list's count type
  PlyRole role = PlyRole::skip;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // byte offset of the body
  int body_line = 0;     // line number of the body's first line (ASCII)
};

// A PLY scalar type by name; size 0 when unknown.
PlyScalar scalar_type(std::string_view type) {
  if (type == "char" || type == "int8") return {1, true, true};
  if (type == "short" || type == "int16") return {2, true, true};
  if (type == "int" || type == "int32") return {4, true, true};
  if (type == "float" || type == "float32") return {4, false, true};
  if (type == "double" || type == "float64") return {8, false, true};
  if (type == "uchar" || type == "uint8") return {1, true, false};
  if (type == "ushort" || type == "uint16") return {2, true, false};
  if (type == "uint" || type == "uint32") return {4, true, false};
  return {};
}

// A header line that is wrong: an Error at its keyword.
class HeaderLine {
 public:
  HeaderLine(const std::string& path, std::string_view line, std::string_view keyword, int number)
      : path_(path), line_(line), keyword_(keyword), number_(number) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(path_, "", what, number_, column_of(line_, keyword_));
  }

 private:
  const std::string& path_;
  std::string_view line_, keyword_;
  int number_;
};

PlyFormat parse_format(const HeaderLine& at, std::string_view rest) {
  std::string_view format, version;
  next_token(rest, format);
  next_token(rest, version);
  PlyFormat out = PlyFormat::ascii;
  if (format == "ascii")
    out = PlyFormat::ascii;
  else if (format == "binary_little_endian")
    out = PlyFormat::binary_little_endian;
  else if (format == "binary_big_endian")
    out = PlyFormat::binary_big_endian;
  else
    at.fail("unknown PLY format '" + std::string(format) +
            "' (expected ascii, binary_little_endian or binary_big_endian)");
  if (version != "1.0")
    at.fail("unsupported PLY version '" + std::string(version) + "' (expected 1.0)");
  return out;
}

PlyElement parse_element(const HeaderLine& at, std::string_view rest) {
  std::string_view name, count;
  PlyElement element;
  if (!next_token(rest, name) || !next_token(rest, count) || !parse_integer(count, element.count) ||
      element.count < 0 || element.count > 0x7FFFFFFFLL)
    at.fail("expected 'element NAME COUNT'");
  element.name = std::string(name);
  return element;
}

PlyProperty parse_property(const HeaderLine& at, std::string_view rest) {
  PlyProperty property;
  std::string_view type, name;
  next_token(rest, type);
  if (type == "list") {
    std::string_view count_type, item_type;
    next_token(rest, count_type);
    next_token(rest, item_type);
    property.list = true;
    property.count = scalar_type(count_type);
    property.value = scalar_type(item_type);
    if (property.count.size == 0 || !property.count.integer)
      at.fail("a list count must be an integer type, found '" + std::string(count_type) + "'");
    if (property.value.size == 0) at.fail("unknown PLY type '" + std::string(item_type) + "'");
  } else {
    property.value = scalar_type(type);
    if (property.value.size == 0) at.fail("unknown PLY type '" + std::string(type) + "'");
  }
  if (!next_token(rest, name)) at.fail("a property needs a name");
  property.name = std::string(name);
  return property;
}

// Marks the properties the reader keeps, and checks that they are there: x, y and z in every
// element "vertex", a vertex list in every element "face".
void assign_roles(const std::string& path, PlyHeader& header) {
  bool have_vertices = false;
  for (const PlyElement& e : header.elements) have_vertices = have_vertices || e.name == "vertex";
  if (!have_vertices) throw Error(path, "", "the PLY header has no 'element vertex'");
  for (PlyElement& e : header.elements) {
    if (e.name == "vertex") {
      for (PlyProperty& p : e.properties)
        if (!p.list && (p.name == "x" || p.name == "y" || p.name == "z"))
          p.role = p.name == "x" ? PlyRole::x : p.name == "y" ? PlyRole::y : PlyRole::z;
      for (PlyRole axis : {PlyRole::x, PlyRole::y, PlyRole::z}) {
        bool found = false;
        for (const PlyProperty& p : e.properties) found = found || p.role == axis;
        if (!found)
          throw Error(path, "element vertex",
                      std::string("the vertices have no '") + "xyz"[static_cast<int>(axis) - 1] +
                          "' property");
      }
    } else if (e.name == "face") {
      PlyProperty* list = nullptr;
      for (PlyProperty& p : e.properties)
        if (!list && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) list = &p;
      if (!list) throw Error(path, "element face", "the faces have no 'vertex_indices' list");
      if (!list->value.integer)
        throw Error(path, "element face", "the faces' vertex indices must be of an integer type");
      list->role = PlyRole::face_vertices;
    }
  }
}

PlyHeader parse_header(const std::string& path, std::string_view bytes) {
  PlyHeader header;
  LineScanner lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply")
    throw Error(path, "", "not a PLY file: expected 'ply' on the first line", 1, 1);
  bool have_format = false, ended = false;
  while (!ended && lines.next(line)) {
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) continue;
    const HeaderLine at(path, line, keyword, lines.line_number());
    if (keyword == "format") {
      header.format = parse_format(at, rest);
      have_format = true;
    } else if (keyword == "element") {
      header.elements.push_back(parse_element(at, rest));
    } else if (keyword == "property") {
      if (header.elements.empty()) at.fail("a property before any element");
      header.elements.back().properties.push_back(parse_property(at, rest));
    } else if (keyword == "end_header") {
      ended = true;
    } else if (keyword != "comment" && keyword != "obj_info") {
      at.fail("unexpected '" + std::string(keyword) + "' in the PLY header");
    }
  }
  if (!ended)
    throw Error(path, "", "the PLY header is truncated: no 'end_header'", lines.line_number(), 1);
  if (!have_format) throw Error(path, "", "the PLY header has no 'format' line");
  header.body = lines.position();
  header.body_line = lines.line_number() + 1;
  assign_roles(path, header);
  return header;
}

std::string element_place(const PlyElement& element, long long index) {
  return element.name + " " + std::to_string(index);
}

std::string truncated(const PlyElement& element) {
  return "the file is truncated: the header says " + std::to_string(element.count) + " " +
         element.name + " elements";
}

// The mesh as the body is walked: positions and faces appended as they come, and the first face
// with a vertex index a Mesh cannot hold (negative, or past 32 bits), reported once the whole
// body is known to be readable.
class PlyMesh {
 public:
  explicit PlyMesh(const std::string& path) : path_(path), mesh_(path) {}

  void reserve_vertices(long long count) { mesh_.reserve_vertices(mesh_.vertex_count() + count); }
  void start_vertex() { xyz_ = Vec3f::Zero(); }
  void set_coordinate(PlyRole axis, float value) { xyz_[static_cast<int>(axis) - 1] = value; }
  void end_vertex() { mesh_.add_vertex(xyz_); }

  void add_index(long long index) {
    const bool fits = index >= 0 && index <= 0xFFFFFFFFLL;
    if (!fits && bad_face_ < 0) {
      bad_face_ = static_cast<long long>(mesh_.face_count());
      bad_index_ = index;
    }
    mesh_.add_index(fits ? static_cast<std::uint32_t>(index) : 0u);
  }
  void end_face() { mesh_.end_face(); }

  Mesh finish() {
    if (bad_face_ >= 0)
      throw Error(path_, "face " + std::to_string(bad_face_),
                  "vertex index " + std::to_string(bad_index_) + " is out of range (the file has " +
                      std::to_string(mesh_.vertex_count()) + " vertices)");
    return mesh_.finish(false);
  }

 private:
  const std::string& path_;
  MeshBuilder mesh_;
  Vec3f xyz_ = Vec3f::Zero();
  long long bad_face_ = -1, bad_index_ = 0;
};

// The whitespace-separated values of an ASCII body, with the line each is on.
class AsciiValues {
 public:
  AsciiValues(std::string_view body, int first_line) : body_(body), line_(first_line) {}

  bool next(std::string_view& token) {
    while (pos_ < body_.size() && is_space(body_[pos_])) {
      if (body_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
      ++pos_;
    }
    if (pos_ == body_.size()) return false;
    std::size_t start = pos_;
    while (pos_ < body_.size() && !is_space(body_[pos_])) ++pos_;
    token = body_.substr(start, pos_ - start);
    return true;
  }
  int line() const { return line_; }
  int column(std::string_view token) const {
    return static_cast<int>(token.data() - body_.data() - line_start_) + 1;
  }

 private:
  std::string_view body_;
  std::size_t pos_ = 0, line_start_ = 0;
  int line_;
};

// A float position from an ASCII token already known to be a finite number: the nearest float
// to the text (as strtof gives), or the double rounded where the float range is passed.
float ascii_float(std::string_view token, double as_double) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  float value = 0;
  auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return static_cast<float>(as_double);
  return value;
}

// Walks an ASCII body: every value a number (an integer for integer types), every list as long as
// its count says; keeps what the properties' roles say.
void read_ascii_body(const std::string& path, const PlyHeader& header, std::string_view bytes,
                     PlyMesh& mesh) {
  AsciiValues values(bytes.substr(header.body), header.body_line);
  std::string_view token;
  for (const PlyElement& element : header.elements) {
    // An element without properties has no values in the body, however many the header declares
    // (walking 2^31 of them, element after element, would hang).
    if (element.properties.empty()) continue;
    const bool vertex = element.name == "vertex";
    // No more than the text can hold (6 bytes a vertex at least), whatever the header says.
    if (vertex) mesh.reserve_vertices(std::min<long long>(element.count, bytes.size() / 6));
    for (long long i = 0; i < element.count; ++i) {
      auto fail = [&](const std::string& what, int column) {
        throw Error(path, element_place(element, i), what, values.line(), column);
      };
      if (vertex) mesh.start_vertex();
      for (const PlyProperty& property : element.properties) {
        long long items = 1;
        if (property.list) {
          if (!values.next(token)) fail(truncated(element), 1);
          if (!parse_integer(token, items) || items < 0 || items > 0xFFFFLL)
            fail("expected a list length, found '" + std::string(token) + "'",
                 values.column(token));
        }
        for (long long k = 0; k < items; ++k) {
          if (!values.next(token)) fail(truncated(element), 1);
          double value = 0;
          long long whole = 0;
          const bool integer = property.value.integer;
          if (!(integer ? parse_integer(token, whole) : parse_number(token, value)))
            fail(std::string("expected ") + (integer ? "an integer" : "a number") + ", found '" +
                     std::string(token) + "'",
                 values.column(token));
          if (!std::isfinite(value))
            fail("the value '" + std::string(token) + "' is not finite", values.column(token));
          if (property.role == PlyRole::face_vertices)
            mesh.add_index(whole);
          else if (property.role != PlyRole::skip)
            mesh.set_coordinate(property.role,
                                integer ? static_cast<float>(whole) : ascii_float(token, value));
        }
        if (property.role == PlyRole::face_vertices) mesh.end_face();
      }
      if (vertex) mesh.end_vertex();
    }
  }
}

// One binary scalar at p, in the file's byte order, as a double (exact for every PLY integer).
double binary_value(const char* p, PlyScalar type, bool big_endian) {
  unsigned char b[8] = {};
  for (int i = 0; i < type.size; ++i)
    b[i] = static_cast<unsigned char>(p[big_endian ? type.size - 1 - i : i]);
  std::uint64_t u = 0;
  for (int i = type.size - 1; i >= 0; --i) u = u << 8 | b[i];
  if (!type.integer) {
    if (type.size == 4) {
      float f = 0;
      const auto bits = static_cast<std::uint32_t>(u);
      std::memcpy(&f, &bits, 4);
      return f;
    }
    double d = 0;
    std::memcpy(&d, &u, 8);
    return d;
  }
  if (!type.is_signed) return static_cast<double>(u);
  if (type.size == 1) return static_cast<signed char>(u);
  if (type.size == 2) return static_cast<std::int16_t>(u);
  return static_cast<std::int32_t>(u);
}

bool has_list(const PlyElement& element) {
  for (const PlyProperty& p : element.properties)
    if (p.list) return true;
  return false;
}

// Bytes of one element whose properties are all scalars.
std::size_t scalar_bytes(const PlyElement& element) {
  std::size_t size = 0;
  for (const PlyProperty& p : element.properties) size += p.value.size;
  return size;
}

// Walks a binary body: every element inside the file, list counts not negative; keeps what the
// properties' roles say. An element without lists is checked against the file in one go.
void read_binary_body(const std::string& path, const PlyHeader& header, std::string_view bytes,
                      PlyMesh& mesh) {
  const bool big = header.format == PlyFormat::binary_big_endian;
  std::size_t pos = header.body;
  for (const PlyElement& element : header.elements) {
    const bool vertex = element.name == "vertex";
    if (!has_list(element)) {
      const std::size_t size = scalar_bytes(element);
      if (static_cast<std::uint64_t>(size) * element.count > bytes.size() - pos) {
        const long long whole = size ? static_cast<long long>((bytes.size() - pos) / size) : 0;
        throw Error(path, element_place(element, whole), truncated(element));
      }
      if (vertex) mesh.reserve_vertices(element.count);
      if (!vertex) {  // nothing kept: skip the whole element
        pos += size * element.count;
        continue;
      }
    }
    for (long long i = 0; i < element.count; ++i) {
      auto need = [&](std::size_t size) {
        if (size > bytes.size() - pos)
          throw Error(path, element_place(element, i), truncated(element));
      };
      if (vertex) mesh.start_vertex();
      for (const PlyProperty& p : element.properties) {
        std::size_t items = 1;
        if (p.list) {
          need(p.count.size);
          const double count = binary_value(bytes.data() + pos, p.count, big);
          if (count < 0)
            throw Error(path, element_place(element, i), "a list has a negative length");
          pos += p.count.size;
          items = static_cast<std::size_t>(count);
        }
        need(p.value.size * items);
        if (p.role == PlyRole::face_vertices) {
          for (std::size_t k = 0; k < items; ++k)
            mesh.add_index(static_cast<long long>(
                binary_value(bytes.data() + pos + k * p.value.size, p.value, big)));
          mesh.end_face();
        } else if (p.role != PlyRole::skip) {
          mesh.set_coordinate(p.role,
                              static_cast<float>(binary_value(bytes.data() + pos, p.value, big)));
        }
        pos += p.value.size * items;
      }
      if (vertex) mesh.end_vertex();
    }
  }
}

}  // namespace

Mesh read_ply(const std::string& path, std::string_view bytes) {
  const PlyHeader header = parse_header(path, bytes);
  PlyMesh mesh(path);
  if (header.format == PlyFormat::ascii)
    read_ascii_body(path, header, bytes, mesh);
  else
    read_binary_body(path, header, bytes, mesh);
  return mesh.finish();
}

}  // namespace autorig::mesh_readers

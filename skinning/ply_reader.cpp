// PLY (ASCII, binary little and big endian) through OpenMesh's PLY reader, into an importer of
// our own that records vertices and faces exactly as the reader passes them (no mesh topology,
// so no face is refused and no vertex duplicated; see mesh_io.cpp for why). Before OpenMesh runs,
// the header is parsed here and the body walked once against it, so that a wrong magic, a
// truncated body or a bad ASCII number (which OpenMesh would read as 0) is an Error naming the
// element and line; afterwards the counts OpenMesh delivered are checked against the header.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

namespace {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

struct PlyProperty {
  std::string name;
  int size = 0;          // bytes of one (binary) value
  bool integer = false;  // an integer type (its ASCII values must be whole numbers)
  bool list = false;
  int count_size = 0;  // bytes of a list's count
  bool count_signed = false;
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

// Bytes of a PLY scalar type, 0 when unknown; `is_signed` for the integer types.
int type_size(std::string_view type, bool& is_signed) {
  is_signed = true;
  if (type == "char" || type == "int8") return 1;
  if (type == "short" || type == "int16") return 2;
  if (type == "int" || type == "int32") return 4;
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  is_signed = false;
  if (type == "uchar" || type == "uint8") return 1;
  if (type == "ushort" || type == "uint16") return 2;
  if (type == "uint" || type == "uint32") return 4;
  return 0;
}

PlyHeader parse_header(const std::string& path, std::string_view bytes) {
  PlyHeader header;
  LineScanner lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply")
    throw Error(path, "", "not a PLY file: expected 'ply' on the first line", 1, 1);
  bool have_format = false, ended = false;
  while (lines.next(line)) {
    int number = lines.line_number();
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) continue;
    auto fail = [&](const std::string& what) {
      throw Error(path, "", what, number, column_of(line, keyword));
    };
    if (keyword == "format") {
      std::string_view format, version;
      next_token(rest, format);
      next_token(rest, version);
      if (format == "ascii")
        header.format = PlyFormat::ascii;
      else if (format == "binary_little_endian")
        header.format = PlyFormat::binary_little_endian;
      else if (format == "binary_big_endian")
        header.format = PlyFormat::binary_big_endian;
      else
        fail("unknown PLY format '" + std::string(format) +
             "' (expected ascii, binary_little_endian or binary_big_endian)");
      if (version != "1.0")
        fail("unsupported PLY version '" + std::string(version) + "' (expected 1.0)");
      have_format = true;
    } else if (keyword == "element") {
      std::string_view name, count;
      PlyElement element;
      if (!next_token(rest, name) || !next_token(rest, count) ||
          !parse_integer(count, element.count) || element.count < 0 || element.count > 0x7FFFFFFFLL)
        fail("expected 'element NAME COUNT'");
      element.name = std::string(name);
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) fail("a property before any element");
      PlyProperty property;
      std::string_view type, name;
      next_token(rest, type);
      bool is_signed = false;
      if (type == "list") {
        std::string_view count_type, item_type;
        next_token(rest, count_type);
        next_token(rest, item_type);
        property.list = true;
        property.count_size = type_size(count_type, property.count_signed);
        property.size = type_size(item_type, is_signed);
        if (property.count_size == 0 || count_type == "float" || count_type == "double" ||
            count_type == "float32" || count_type == "float64")
          fail("a list count must be an integer type, found '" + std::string(count_type) + "'");
        if (property.size == 0) fail("unknown PLY type '" + std::string(item_type) + "'");
        property.integer =
            item_type.find("float") == std::string_view::npos && item_type != "double";
      } else {
        property.size = type_size(type, is_signed);
        if (property.size == 0) fail("unknown PLY type '" + std::string(type) + "'");
        property.integer = type.find("float") == std::string_view::npos && type != "double";
      }
      if (!next_token(rest, name)) fail("a property needs a name");
      property.name = std::string(name);
      header.elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      ended = true;
      break;
    } else if (keyword == "comment" || keyword == "obj_info") {
      continue;
    } else {
      fail("unexpected '" + std::string(keyword) + "' in the PLY header");
    }
  }
  if (!ended)
    throw Error(path, "", "the PLY header is truncated: no 'end_header'", lines.line_number(), 1);
  if (!have_format) throw Error(path, "", "the PLY header has no 'format' line");
  header.body = lines.position();
  header.body_line = lines.line_number() + 1;

  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : header.elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) throw Error(path, "", "the PLY header has no 'element vertex'");
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const PlyProperty& p : vertex->properties) found = found || (p.name == axis && !p.list);
    if (!found)
      throw Error(path, "element vertex",
                  std::string("the vertices have no '") + axis + "' property");
  }
  for (const PlyElement& e : header.elements) {
    if (e.name != "face") continue;
    bool found = false;
    for (const PlyProperty& p : e.properties)
      found = found || (p.list && (p.name == "vertex_indices" || p.name == "vertex_index"));
    if (!found) throw Error(path, "element face", "the faces have no 'vertex_indices' list");
  }
  return header;
}

std::string element_place(const PlyElement& element, long long index) {
  return element.name + " " + std::to_string(index);
}

// Walks an ASCII body: every value a number, every list as long as its count says.
void check_ascii_body(const std::string& path, const PlyHeader& header, std::string_view bytes) {
  std::string_view body = bytes.substr(header.body);
  std::size_t pos = 0;
  int line = header.body_line;
  std::size_t line_start = 0;
  auto next = [&](std::string_view& token) {
    while (pos < body.size() && is_space(body[pos])) {
      if (body[pos] == '\n') {
        ++line;
        line_start = pos + 1;
      }
      ++pos;
    }
    if (pos == body.size()) return false;
    std::size_t start = pos;
    while (pos < body.size() && !is_space(body[pos])) ++pos;
    token = body.substr(start, pos - start);
    return true;
  };
  auto column = [&](std::string_view token) {
    return static_cast<int>(token.data() - body.data() - line_start) + 1;
  };
  std::string_view token;
  for (const PlyElement& element : header.elements) {
    for (long long i = 0; i < element.count; ++i) {
      for (const PlyProperty& property : element.properties) {
        long long items = 1;
        if (property.list) {
          if (!next(token))
            throw Error(path, element_place(element, i),
                        "the file is truncated: the header says " + std::to_string(element.count) +
                            " " + element.name + " elements",
                        line, 1);
          if (!parse_integer(token, items) || items < 0 || items > 0xFFFFLL)
            throw Error(path, element_place(element, i),
                        "expected a list length, found '" + std::string(token) + "'", line,
                        column(token));
        }
        for (long long k = 0; k < items; ++k) {
          if (!next(token))
            throw Error(path, element_place(element, i),
                        "the file is truncated: the header says " + std::to_string(element.count) +
                            " " + element.name + " elements",
                        line, 1);
          // OpenMesh reads ASCII values with operator>>, which stops at "nan", "inf" or a
          // fraction in an integer: anything it would misread is refused here.
          double value = 0;
          long long whole = 0;
          bool ok = property.integer ? parse_integer(token, whole) : parse_number(token, value);
          if (!ok)
            throw Error(path, element_place(element, i),
                        std::string("expected ") + (property.integer ? "an integer" : "a number") +
                            ", found '" + std::string(token) + "'",
                        line, column(token));
          if (!std::isfinite(value))
            throw Error(path, element_place(element, i),
                        "the value '" + std::string(token) + "' is not finite", line,
                        column(token));
        }
      }
    }
  }
}

long long read_count(const char* p, int size, bool is_signed, bool big_endian) {
  unsigned char b[4] = {0, 0, 0, 0};
  for (int i = 0; i < size; ++i)
    b[i] = static_cast<unsigned char>(p[big_endian ? size - 1 - i : i]);
  std::uint32_t u = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
                    static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  if (!is_signed) return static_cast<long long>(u);
  if (size == 1) return static_cast<signed char>(b[0]);
  if (size == 2) return static_cast<std::int16_t>(static_cast<std::uint16_t>(u));
  return static_cast<std::int32_t>(u);
}

// Walks a binary body: every element inside the file, list counts not negative.
void check_binary_body(const std::string& path, const PlyHeader& header, std::string_view bytes) {
  bool big = header.format == PlyFormat::binary_big_endian;
  std::size_t pos = header.body;
  for (const PlyElement& element : header.elements) {
    bool fixed = true;
    std::size_t fixed_size = 0;
    for (const PlyProperty& p : element.properties) {
      fixed = fixed && !p.list;
      fixed_size += static_cast<std::size_t>(p.size);
    }
    if (fixed) {  // one size check for the whole element
      std::uint64_t need =
          static_cast<std::uint64_t>(fixed_size) * static_cast<std::uint64_t>(element.count);
      if (need > bytes.size() - pos) {
        long long whole =
            fixed_size ? static_cast<long long>((bytes.size() - pos) / fixed_size) : 0;
        throw Error(path, element_place(element, whole),
                    "the file is truncated: the header says " + std::to_string(element.count) +
                        " " + element.name + " elements");
      }
      pos += static_cast<std::size_t>(need);
      continue;
    }
    for (long long i = 0; i < element.count; ++i) {
      for (const PlyProperty& p : element.properties) {
        std::size_t size = static_cast<std::size_t>(p.size);
        if (p.list) {
          auto count_size = static_cast<std::size_t>(p.count_size);
          if (count_size > bytes.size() - pos)
            throw Error(path, element_place(element, i),
                        "the file is truncated: the header says " + std::to_string(element.count) +
                            " " + element.name + " elements");
          long long items = read_count(bytes.data() + pos, p.count_size, p.count_signed, big);
          if (items < 0)
            throw Error(path, element_place(element, i), "a list has a negative length");
          pos += count_size;
          size *= static_cast<std::size_t>(items);
        }
        if (size > bytes.size() - pos)
          throw Error(path, element_place(element, i),
                      "the file is truncated: the header says " + std::to_string(element.count) +
                          " " + element.name + " elements");
        pos += size;
      }
    }
  }
}

// Records what the OpenMesh reader passes, in its order: nothing refused, nothing duplicated.
class RecordingImporter : public OpenMesh::IO::BaseImporter {
 public:
  explicit RecordingImporter(Mesh& mesh) : mesh_(mesh) {}

  long long bad_face = -1, bad_index = 0;  // the first face with a negative index

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    mesh_.positions.emplace_back(p[0], p[1], p[2]);
    return OpenMesh::VertexHandle(static_cast<int>(mesh_.positions.size() - 1));
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    return add_vertex(OpenMesh::Vec3f(static_cast<float>(p[0]), static_cast<float>(p[1]),
                                      static_cast<float>(p[2])));
  }
  OpenMesh::VertexHandle add_vertex() override { return add_vertex(OpenMesh::Vec3f(0, 0, 0)); }
  void set_point(OpenMesh::VertexHandle v, const OpenMesh::Vec3f& p) override {
    if (v.idx() >= 0 && static_cast<std::size_t>(v.idx()) < mesh_.positions.size())
      mesh_.positions[v.idx()] = Vec3f(p[0], p[1], p[2]);
  }
  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    if (mesh_.face_start.empty()) mesh_.face_start.push_back(0);
    auto face = static_cast<long long>(mesh_.face_start.size() - 1);
    for (OpenMesh::VertexHandle v : indices) {
      // check_mesh reports indices past the end; a negative one cannot be stored, so say it here.
      if (v.idx() < 0 && bad_face < 0) {
        bad_face = face;
        bad_index = v.idx();
      }
      mesh_.face_vertices.push_back(v.idx() < 0 ? 0u : static_cast<std::uint32_t>(v.idx()));
    }
    mesh_.face_start.push_back(static_cast<std::uint32_t>(mesh_.face_vertices.size()));
    return OpenMesh::FaceHandle(static_cast<int>(face));
  }
  void reserve(unsigned int vertices, unsigned int, unsigned int faces) override {
    mesh_.positions.reserve(vertices);
    mesh_.face_start.reserve(static_cast<std::size_t>(faces) + 1);
    mesh_.face_vertices.reserve(static_cast<std::size_t>(faces) * 3);
  }
  std::size_t n_vertices() const override { return mesh_.positions.size(); }
  std::size_t n_faces() const override { return mesh_.face_count(); }
  std::size_t n_edges() const override { return 0; }

  // Everything else the readers may report (normals, colours, texture coordinates, halfedge
  // structure of .om files) is of no use to skinning.
  OpenMesh::HalfedgeHandle add_edge(OpenMesh::VertexHandle, OpenMesh::VertexHandle) override {
    return OpenMesh::HalfedgeHandle();
  }
  OpenMesh::FaceHandle add_face(OpenMesh::HalfedgeHandle) override {
    return OpenMesh::FaceHandle();
  }
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                          const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle,
                          const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(OpenMesh::FaceHandle, int) override {}
  void set_halfedge(OpenMesh::VertexHandle, OpenMesh::HalfedgeHandle) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(OpenMesh::VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(OpenMesh::HalfedgeHandle, OpenMesh::HalfedgeHandle) override {}
  void set_face(OpenMesh::HalfedgeHandle, OpenMesh::FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(OpenMesh::VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(OpenMesh::HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(OpenMesh::HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(OpenMesh::FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(OpenMesh::FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(OpenMesh::FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  Mesh& mesh_;
};

// Silences OpenMesh's own error stream while it reads: problems are ours to report.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : was_enabled_(::omerr().is_enabled()) { ::omerr().disable(); }
  ~QuietOpenMesh() {
    if (was_enabled_) ::omerr().enable();
  }
  QuietOpenMesh(const QuietOpenMesh&) = delete;
  QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

 private:
  bool was_enabled_;
};

}  // namespace

Mesh read_ply(const std::string& path, std::string_view bytes) {
  PlyHeader header = parse_header(path, bytes);
  if (header.format == PlyFormat::ascii)
    check_ascii_body(path, header, bytes);
  else
    check_binary_body(path, header, bytes);

  long long vertex_count = 0, face_count = 0;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") vertex_count = e.count;
    if (e.name == "face") face_count = e.count;
  }

  Mesh mesh;
  mesh.file = path;
  RecordingImporter importer(mesh);
  OpenMesh::IO::Options options;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open the file for reading");
  bool ok = false;
  {
    QuietOpenMesh quiet;
    ok = OpenMesh::IO::IOManager().read(in, "ply", importer, options);
  }
  if (!ok) throw Error(path, "", "OpenMesh's PLY reader could not read the file");
  if (static_cast<long long>(mesh.positions.size()) != vertex_count ||
      static_cast<long long>(mesh.face_count()) != face_count)
    throw Error(path, "",
                "read " + std::to_string(mesh.positions.size()) + " vertices and " +
                    std::to_string(mesh.face_count()) + " faces, the header says " +
                    std::to_string(vertex_count) + " and " + std::to_string(face_count));
  if (importer.bad_face >= 0)
    throw Error(path, "face " + std::to_string(importer.bad_face),
                "vertex index " + std::to_string(importer.bad_index) +
                    " is out of range (the file has " + std::to_string(vertex_count) +
                    " vertices)");
  return mesh;
}

}  // namespace autorig::mesh_readers

// STL: a triangle soup. The file's vertices are, by our definition, three per facet in file order
// (facet f has vertices 3f, 3f+1, 3f+2), so weights map back to the file one to one and a
// degenerate facet keeps its three vertices; shells weld coincident positions afterwards.
// Binary STL is told from ASCII by its size (84 + 50 x facets bytes, even when its header starts
// with "solid", as some exporters write); ASCII STL is read line by line ("facet", "vertex",
// "endfacet" ...). Several "solid"s in one ASCII file are separate objects.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

namespace {

std::uint32_t little_u32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

float little_f32(const char* p) {
  std::uint32_t bits = little_u32(p);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  return bytes.substr(i, 5) == "solid";
}

// The facet of the last three vertices.
void add_triangle_face(MeshBuilder& mesh) {
  auto first = static_cast<std::uint32_t>(mesh.vertex_count() - 3);
  mesh.add_index(first);
  mesh.add_index(first + 1);
  mesh.add_index(first + 2);
  mesh.end_face();
}

Mesh read_binary_stl(const std::string& path, std::string_view bytes) {
  std::uint64_t facets = little_u32(bytes.data() + 80);
  if (facets > 0x55555554u) throw Error(path, "", "binary STL: too many facets");
  MeshBuilder mesh(path);
  mesh.reserve_vertices(facets * 3);
  mesh.reserve_faces(facets, facets * 3);
  for (std::uint64_t f = 0; f < facets; ++f) {
    const char* record = bytes.data() + 84 + 50 * f;
    for (int corner = 0; corner < 3; ++corner) {
      const char* p = record + 12 + 12 * corner;
      Vec3f position(little_f32(p), little_f32(p + 4), little_f32(p + 8));
      if (!position.allFinite())
        throw Error(path, "facet " + std::to_string(f),
                    "a vertex position is not finite (NaN or infinity)");
      mesh.add_vertex(position);
    }
    add_triangle_face(mesh);
  }
  return mesh.finish(false);
}

// ASCII STL, a line at a time: "solid" .. "endsolid" around "facet" .. "endfacet" blocks of
// "outer loop", three "vertex x y z" and "endloop".
class AsciiStlReader {
 public:
  explicit AsciiStlReader(const std::string& path) : path_(path), mesh_(path) {}

  void line(std::string_view line, int number) {
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) return;
    const Place at{path_, line, keyword, number};
    if (keyword == "solid" || keyword == "endsolid")
      solid(at, keyword == "solid");
    else if (keyword == "facet" || keyword == "endfacet")
      facet(at, keyword == "facet");
    else if (keyword == "outer" || keyword == "endloop") {
      if (!in_facet_) at.fail("'" + std::string(keyword) + "' outside a facet");
    } else if (keyword == "vertex")
      vertex(at, rest);
    else
      at.fail("unexpected '" + std::string(keyword) +
              "' (expected facet, vertex, endfacet or endsolid)");
  }

  Mesh finish(int last_line) {
    if (in_facet_)
      throw Error(path_, "", "the file is truncated: it ends inside the facet that starts here",
                  facet_line_, 1);
    if (in_solid_)
      throw Error(path_, "", "the file is truncated: it ends before 'endsolid'", last_line, 1);
    return mesh_.finish(solids_ > 1);
  }

 private:
  // A line's keyword, for errors.
  struct Place {
    const std::string& path;
    std::string_view line, keyword;
    int number;
    [[noreturn]] void fail(const std::string& what) const {
      throw Error(path, "", what, number, column_of(line, keyword));
    }
  };

  void solid(const Place& at, bool starts) {
    if (starts) {
      if (in_solid_) at.fail("'solid' inside a solid (missing 'endsolid')");
      in_solid_ = true;
      ++solids_;
      return;
    }
    if (!in_solid_) at.fail("'endsolid' without 'solid'");
    if (in_facet_) at.fail("'endsolid' inside a facet (missing 'endfacet')");
    in_solid_ = false;
  }

  void facet(const Place& at, bool starts) {
    if (starts) {
      if (!in_solid_) at.fail("'facet' outside a solid");
      if (in_facet_) at.fail("'facet' inside a facet (missing 'endfacet')");
      in_facet_ = true;
      corners_ = 0;
      facet_line_ = at.number;
      return;
    }
    if (!in_facet_) at.fail("'endfacet' without 'facet'");
    if (corners_ != 3)
      at.fail("a facet needs exactly 3 vertices, this one has " + std::to_string(corners_));
    add_triangle_face(mesh_);
    in_facet_ = false;
  }

  void vertex(const Place& at, std::string_view rest) {
    if (!in_facet_) at.fail("'vertex' outside a facet");
    if (++corners_ > 3) at.fail("a facet has more than 3 vertices");
    Vec3f position;
    if (!read_xyz(rest, position, path_, at.line, at.number))
      at.fail("a vertex needs three coordinates");
    if (!position.allFinite()) at.fail("the vertex position is not finite (NaN or infinity)");
    mesh_.add_vertex(position, solids_ - 1);
  }

  const std::string& path_;
  MeshBuilder mesh_;
  std::uint32_t solids_ = 0;
  bool in_solid_ = false, in_facet_ = false;
  int corners_ = 0, facet_line_ = 0;
};

Mesh read_ascii_stl(const std::string& path, std::string_view text) {
  AsciiStlReader reader(path);
  LineScanner lines(text);
  std::string_view line;
  while (lines.next(line)) reader.line(line, lines.line_number());
  return reader.finish(lines.line_number());
}

}  // namespace

Mesh read_stl(const std::string& path, std::string_view bytes) {
  if (bytes.size() >= 84) {
    std::uint64_t facets = little_u32(bytes.data() + 80);
    if (84 + 50 * facets == bytes.size()) return read_binary_stl(path, bytes);
  }
  if (starts_with_solid(bytes)) return read_ascii_stl(path, bytes);
  if (bytes.size() < 84)
    throw Error(
        path, "",
        "not an STL file: too short for binary STL (84 bytes at least) and no 'solid' header");
  std::uint64_t facets = little_u32(bytes.data() + 80);
  throw Error(path, "",
              "binary STL of the wrong size: its header says " + std::to_string(facets) +
                  " facets (" + std::to_string(84 + 50 * facets) + " bytes), the file has " +
                  std::to_string(bytes.size()) + " bytes (truncated, or not an STL file)");
}

}  // namespace autorig::mesh_readers

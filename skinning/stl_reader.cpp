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

void add_triangle_face(Mesh& mesh) {
  auto first = static_cast<std::uint32_t>(mesh.positions.size() - 3);
  mesh.face_vertices.push_back(first);
  mesh.face_vertices.push_back(first + 1);
  mesh.face_vertices.push_back(first + 2);
  mesh.face_start.push_back(static_cast<std::uint32_t>(mesh.face_vertices.size()));
}

Mesh read_binary_stl(const std::string& path, std::string_view bytes) {
  std::uint64_t facets = little_u32(bytes.data() + 80);
  if (facets > 0x55555554u) throw Error(path, "", "binary STL: too many facets");
  Mesh mesh;
  mesh.file = path;
  mesh.positions.reserve(static_cast<std::size_t>(facets) * 3);
  mesh.face_vertices.reserve(static_cast<std::size_t>(facets) * 3);
  mesh.face_start.reserve(static_cast<std::size_t>(facets) + 1);
  mesh.face_start.push_back(0);
  for (std::uint64_t f = 0; f < facets; ++f) {
    const char* record = bytes.data() + 84 + 50 * f;
    for (int corner = 0; corner < 3; ++corner) {
      const char* p = record + 12 + 12 * corner;
      Vec3f position(little_f32(p), little_f32(p + 4), little_f32(p + 8));
      if (!position.allFinite())
        throw Error(path, "facet " + std::to_string(f),
                    "a vertex position is not finite (NaN or infinity)");
      mesh.positions.push_back(position);
    }
    add_triangle_face(mesh);
  }
  if (facets == 0) mesh.face_start.clear();
  return mesh;
}

Mesh read_ascii_stl(const std::string& path, std::string_view text) {
  Mesh mesh;
  mesh.file = path;
  mesh.face_start.push_back(0);
  std::vector<std::uint32_t> object_of_vertex;
  std::uint32_t solids = 0;
  bool in_solid = false, in_facet = false;
  int corners = 0, facet_line = 0;
  LineScanner lines(text);
  std::string_view line;
  while (lines.next(line)) {
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) continue;
    int number = lines.line_number();
    auto fail = [&](const std::string& what) {
      throw Error(path, "", what, number, column_of(line, keyword));
    };
    if (keyword == "solid") {
      if (in_solid) fail("'solid' inside a solid (missing 'endsolid')");
      in_solid = true;
      ++solids;
    } else if (keyword == "endsolid") {
      if (!in_solid) fail("'endsolid' without 'solid'");
      if (in_facet) fail("'endsolid' inside a facet (missing 'endfacet')");
      in_solid = false;
    } else if (keyword == "facet") {
      if (!in_solid) fail("'facet' outside a solid");
      if (in_facet) fail("'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      corners = 0;
      facet_line = number;
    } else if (keyword == "outer" || keyword == "endloop") {
      if (!in_facet) fail("'" + std::string(keyword) + "' outside a facet");
    } else if (keyword == "vertex") {
      if (!in_facet) fail("'vertex' outside a facet");
      if (++corners > 3) fail("a facet has more than 3 vertices");
      float xyz[3];
      for (float& c : xyz) {
        std::string_view token;
        if (!next_token(rest, token)) fail("a vertex needs three coordinates");
        if (!parse_number(token, c))
          throw Error(path, "", "expected a number, found '" + std::string(token) + "'", number,
                      column_of(line, token));
      }
      Vec3f position(xyz[0], xyz[1], xyz[2]);
      if (!position.allFinite()) fail("the vertex position is not finite (NaN or infinity)");
      mesh.positions.push_back(position);
      object_of_vertex.push_back(solids - 1);
    } else if (keyword == "endfacet") {
      if (!in_facet) fail("'endfacet' without 'facet'");
      if (corners != 3)
        fail("a facet needs exactly 3 vertices, this one has " + std::to_string(corners));
      add_triangle_face(mesh);
      in_facet = false;
    } else {
      fail("unexpected '" + std::string(keyword) +
           "' (expected facet, vertex, endfacet or endsolid)");
    }
  }
  if (in_facet)
    throw Error(path, "", "the file is truncated: it ends inside the facet that starts here",
                facet_line, 1);
  if (in_solid)
    throw Error(path, "", "the file is truncated: it ends before 'endsolid'", lines.line_number(),
                1);
  if (solids > 1) mesh.object = std::move(object_of_vertex);
  if (mesh.face_start.size() == 1) mesh.face_start.clear();
  return mesh;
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

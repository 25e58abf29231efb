// Wavefront OBJ: "v x y z" lines are the vertices, in order; "f" lines are faces of any size, with
// 1-based or negative (relative) indices, optionally "v/vt/vn". Everything else (vt, vn, groups,
// materials, lines, points, curves) is ignored. Objects ("o" statements) number the vertices
// defined under them, so that welding never joins two objects; groups ("g") do not, since they
// are often material or smoothing groups inside one piece. A file without "o" is one object.
#include <cmath>
#include <string>
#include <vector>

#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

namespace {

struct ForwardReference {
  std::size_t face;
  long long index;  // 0-based
  int line, column;
};

}  // namespace

Mesh read_obj(const std::string& path, std::string_view text) {
  Mesh mesh;
  mesh.file = path;
  mesh.face_start.push_back(0);
  std::vector<std::uint32_t> object_of_vertex;
  std::uint32_t current_object = 0;
  bool vertices_since_object = false, any_object = false;
  std::vector<ForwardReference> forward;  // indices to vertices defined later in the file
  std::string joined;                     // a line continued with '\' (rare)

  LineScanner lines(text);
  std::string_view raw;
  while (lines.next(raw)) {
    int line_number = lines.line_number();
    std::string_view line = raw;
    if (!line.empty() && line.back() == '\\') {
      joined.assign(line.substr(0, line.size() - 1));
      std::string_view more;
      while (lines.next(more)) {
        bool continues = !more.empty() && more.back() == '\\';
        joined += ' ';
        joined.append(continues ? more.substr(0, more.size() - 1) : more);
        if (!continues) break;
      }
      line = joined;
    }
    line = strip_comment(line);
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) continue;

    if (keyword == "v") {
      float xyz[3];
      for (float& c : xyz) {
        std::string_view token;
        if (!next_token(rest, token))
          throw Error(path, "", "a vertex needs three coordinates (v x y z)", line_number,
                      column_of(line, keyword));
        if (!parse_number(token, c))
          throw Error(path, "", "expected a number, found '" + std::string(token) + "'",
                      line_number, column_of(line, token));
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        throw Error(path, "vertex " + std::to_string(mesh.positions.size()),
                    "the position is not finite (NaN or infinity)", line_number, 1);
      mesh.positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      object_of_vertex.push_back(current_object);
      vertices_since_object = true;
    } else if (keyword == "f" || keyword == "fo") {
      std::size_t face = mesh.face_start.size() - 1;
      std::size_t first = mesh.face_vertices.size();
      std::string_view token;
      while (next_token(rest, token)) {
        std::string_view number = token.substr(0, token.find('/'));
        long long index = 0;
        if (!parse_integer(number, index))
          throw Error(path, "", "expected a vertex index, found '" + std::string(token) + "'",
                      line_number, column_of(line, token));
        long long count = static_cast<long long>(mesh.positions.size());
        if (index == 0)
          throw Error(path, "", "vertex index 0 is invalid (OBJ indices start at 1)", line_number,
                      column_of(line, token));
        long long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0)
          throw Error(path, "",
                      "vertex index " + std::to_string(index) + " is out of range (" +
                          std::to_string(count) + " vertices so far)",
                      line_number, column_of(line, token));
        if (resolved >= 0xFFFFFFFFLL)
          throw Error(path, "", "vertex index too large", line_number, column_of(line, token));
        if (resolved >= count)
          forward.push_back({face, resolved, line_number, column_of(line, token)});
        mesh.face_vertices.push_back(static_cast<std::uint32_t>(resolved));
      }
      if (mesh.face_vertices.size() - first < 3)
        throw Error(path, "", "a face needs at least 3 vertices", line_number,
                    column_of(line, keyword));
      mesh.face_start.push_back(static_cast<std::uint32_t>(mesh.face_vertices.size()));
    } else if (keyword == "o") {
      if (vertices_since_object) ++current_object;  // an object with no vertices takes no number
      vertices_since_object = false;
      any_object = true;
    }
  }

  for (const ForwardReference& ref : forward)
    if (ref.index >= static_cast<long long>(mesh.positions.size()))
      throw Error(path, "",
                  "vertex index " + std::to_string(ref.index + 1) +
                      " is out of range (the file has " + std::to_string(mesh.positions.size()) +
                      " vertices)",
                  ref.line, ref.column);
  if (any_object) mesh.object = std::move(object_of_vertex);
  if (mesh.face_start.size() == 1) mesh.face_start.clear();
  return mesh;
}

}  // namespace autorig::mesh_readers

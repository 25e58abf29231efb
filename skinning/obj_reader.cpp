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

// The next line with its continuations ('\' at the end) joined into `joined`; false at the end.
bool next_logical_line(LineScanner& lines, std::string& joined, std::string_view& line,
                       int& line_number) {
  if (!lines.next(line)) return false;
  line_number = lines.line_number();
  if (line.empty() || line.back() != '\\') return true;
  joined.assign(line.substr(0, line.size() - 1));
  std::string_view more;
  while (lines.next(more)) {
    bool continues = !more.empty() && more.back() == '\\';
    joined += ' ';
    joined.append(continues ? more.substr(0, more.size() - 1) : more);
    if (!continues) break;
  }
  line = joined;
  return true;
}

class ObjReader {
 public:
  explicit ObjReader(const std::string& path) : path_(path), mesh_(path) {}

  void line(std::string_view line, int line_number) {
    line = strip_comment(line);
    std::string_view rest = line, keyword;
    if (!next_token(rest, keyword)) return;
    if (keyword == "v") {
      vertex(line, keyword, rest, line_number);
    } else if (keyword == "f" || keyword == "fo") {
      face(line, keyword, rest, line_number);
    } else if (keyword == "o") {
      if (vertices_since_object_) ++current_object_;  // an object with no vertices takes no number
      vertices_since_object_ = false;
      any_object_ = true;
    }
  }

  // The mesh, once every face's forward references are known to exist.
  Mesh finish() {
    const std::size_t count = mesh_.vertex_count();
    for (const ForwardReference& ref : forward_)
      if (ref.index >= static_cast<long long>(count))
        throw Error(path_, "",
                    "vertex index " + std::to_string(ref.index + 1) +
                        " is out of range (the file has " + std::to_string(count) + " vertices)",
                    ref.line, ref.column);
    return mesh_.finish(any_object_);
  }

 private:
  void vertex(std::string_view line, std::string_view keyword, std::string_view rest,
              int line_number) {
    Vec3f xyz;
    if (!read_xyz(rest, xyz, path_, line, line_number))
      throw Error(path_, "", "a vertex needs three coordinates (v x y z)", line_number,
                  column_of(line, keyword));
    if (!xyz.allFinite())
      throw Error(path_, "vertex " + std::to_string(mesh_.vertex_count()),
                  "the position is not finite (NaN or infinity)", line_number, 1);
    mesh_.add_vertex(xyz, current_object_);
    vertices_since_object_ = true;
  }

  void face(std::string_view line, std::string_view keyword, std::string_view rest,
            int line_number) {
    std::string_view token;
    while (next_token(rest, token)) {
      const int column = column_of(line, token);
      std::string_view number = token.substr(0, token.find('/'));
      long long index = 0;
      if (!parse_integer(number, index))
        throw Error(path_, "", "expected a vertex index, found '" + std::string(token) + "'",
                    line_number, column);
      long long count = static_cast<long long>(mesh_.vertex_count());
      if (index == 0)
        throw Error(path_, "", "vertex index 0 is invalid (OBJ indices start at 1)", line_number,
                    column);
      long long resolved = index > 0 ? index - 1 : count + index;
      if (resolved < 0)
        throw Error(path_, "",
                    "vertex index " + std::to_string(index) + " is out of range (" +
                        std::to_string(count) + " vertices so far)",
                    line_number, column);
      if (resolved >= 0xFFFFFFFFLL)
        throw Error(path_, "", "vertex index too large", line_number, column);
      if (resolved >= count)
        forward_.push_back({mesh_.face_count(), resolved, line_number, column});
      mesh_.add_index(static_cast<std::uint32_t>(resolved));
    }
    if (mesh_.open_face_size() < 3)
      throw Error(path_, "", "a face needs at least 3 vertices", line_number,
                  column_of(line, keyword));
    mesh_.end_face();
  }

  const std::string& path_;
  MeshBuilder mesh_;
  std::uint32_t current_object_ = 0;
  bool vertices_since_object_ = false, any_object_ = false;
  std::vector<ForwardReference> forward_;  // indices to vertices defined later in the file
};

}  // namespace

Mesh read_obj(const std::string& path, std::string_view text) {
  ObjReader reader(path);
  LineScanner lines(text);
  std::string joined;  // a line continued with '\' (rare)
  std::string_view line;
  int line_number = 0;
  while (next_logical_line(lines, joined, line, line_number)) reader.line(line, line_number);
  return reader.finish();
}

}  // namespace autorig::mesh_readers

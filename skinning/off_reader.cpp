// OFF (Geomview, ASCII): a keyword line ("OFF", or with the prefixes ST, C, N, 4 such as "COFF",
// "NOFF", "STCOFF", "4OFF"), the counts "vertices faces [edges]" (on the keyword line or the next
// one), then one vertex per line (x y z, or x y z w for 4OFF, then any per-vertex extras) and one
// face per line ("n i1 .. in", then any face colour). '#' starts a comment anywhere. Indices are
// 0-based. Binary OFF and nOFF (other dimensions) are refused with a clear error.
#include <algorithm>
#include <cmath>
#include <string>

#include "skinning/mesh_readers.h"

namespace autorig::mesh_readers {

namespace {

struct OffKeyword {
  bool valid = false, homogeneous = false, other_dimension = false;
};

OffKeyword parse_keyword(std::string_view token) {
  OffKeyword out;
  if (token.size() < 3 || token.substr(token.size() - 3) != "OFF") return out;
  std::string_view prefix = token.substr(0, token.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix.front() == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix.front() == 'N') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix.front() == '4') {
    out.homogeneous = true;
    prefix.remove_prefix(1);
  }
  if (!prefix.empty() && prefix.front() == 'n') {
    out.other_dimension = true;
    prefix.remove_prefix(1);
  }
  out.valid = prefix.empty();
  return out;
}

// The next line that is not blank once its comment is removed.
bool next_content_line(LineScanner& lines, std::string_view& line) {
  std::string_view raw;
  while (lines.next(raw)) {
    line = strip_comment(raw);
    std::string_view rest = line, token;
    if (next_token(rest, token)) return true;
  }
  return false;
}

long long count_token(const std::string& path, std::string_view line, std::string_view token,
                      int line_number, const char* what) {
  long long value = 0;
  if (!parse_integer(token, value) || value < 0 || value > 0x7FFFFFFFLL)
    throw Error(
        path, "",
        std::string("expected the number of ") + what + ", found '" + std::string(token) + "'",
        line_number, column_of(line, token));
  return value;
}

// What the header says: the keyword's variant and the counts.
struct OffHeader {
  bool homogeneous = false;
  long long vertex_count = 0, face_count = 0;
};

OffHeader read_off_header(const std::string& path, LineScanner& lines) {
  std::string_view line;
  if (!next_content_line(lines, line))
    throw Error(path, "", "the file is empty (expected an 'OFF' header)");
  std::string_view rest = line, token;
  next_token(rest, token);
  OffKeyword keyword = parse_keyword(token);
  if (!keyword.valid)
    throw Error(
        path, "",
        "not an OFF file: expected 'OFF' on the first line, found '" + std::string(token) + "'",
        lines.line_number(), column_of(line, token));
  if (keyword.other_dimension)
    throw Error(path, "", "nOFF (a dimension other than 3) is not supported", lines.line_number(),
                1);
  // The counts follow the keyword on its line, or come on the next content line.
  std::string_view counts_line = line;
  std::string_view probe = rest;
  if (next_token(probe, token)) {
    if (token == "BINARY")
      throw Error(path, "", "binary OFF is not supported; save it as ASCII OFF",
                  lines.line_number(), column_of(line, token));
  } else {
    if (!next_content_line(lines, counts_line))
      throw Error(path, "", "the file ends before the vertex and face counts", lines.line_number(),
                  1);
    rest = counts_line;
  }
  std::string_view vertices_token, faces_token;
  if (!next_token(rest, vertices_token) || !next_token(rest, faces_token))
    throw Error(path, "", "expected the counts 'vertices faces edges'", lines.line_number(), 1);
  OffHeader header;
  header.homogeneous = keyword.homogeneous;
  header.vertex_count =
      count_token(path, counts_line, vertices_token, lines.line_number(), "vertices");
  header.face_count = count_token(path, counts_line, faces_token, lines.line_number(), "faces");
  return header;
}

// Vertex v on `line`: x y z (or x y z w), then anything.
Vec3f read_off_vertex(const std::string& path, std::string_view line, int line_number, long long v,
                      bool homogeneous) {
  std::string_view rest = line, token;
  const int coordinates = homogeneous ? 4 : 3;
  double xyzw[4] = {0, 0, 0, 1};
  for (int c = 0; c < coordinates; ++c) {
    if (!next_token(rest, token))
      throw Error(path, "vertex " + std::to_string(v),
                  "expected " + std::to_string(coordinates) + " coordinates", line_number, 1);
    if (!parse_number(token, xyzw[c]))
      throw Error(path, "vertex " + std::to_string(v),
                  "expected a number, found '" + std::string(token) + "'", line_number,
                  column_of(line, token));
  }
  if (homogeneous) {
    if (xyzw[3] == 0)
      throw Error(path, "vertex " + std::to_string(v),
                  "a homogeneous coordinate w of 0 is a point at infinity", line_number, 1);
    for (int c = 0; c < 3; ++c) xyzw[c] /= xyzw[3];
  }
  Vec3f p(static_cast<float>(xyzw[0]), static_cast<float>(xyzw[1]), static_cast<float>(xyzw[2]));
  if (!p.allFinite())
    throw Error(path, "vertex " + std::to_string(v), "the position is not finite (NaN or infinity)",
                line_number, 1);
  return p;
}

// Face f on `line`: "n i1 .. in", then anything.
void read_off_face(const std::string& path, std::string_view line, int line_number, long long f,
                   long long vertex_count, MeshBuilder& mesh) {
  std::string_view rest = line, token;
  next_token(rest, token);
  const std::string place = "face " + std::to_string(f);
  long long size = 0;
  if (!parse_integer(token, size) || size < 0)
    throw Error(path, place, "expected the face's vertex count, found '" + std::string(token) + "'",
                line_number, column_of(line, token));
  if (size < 3)
    throw Error(path, place, "a face needs at least 3 vertices", line_number,
                column_of(line, token));
  for (long long i = 0; i < size; ++i) {
    if (!next_token(rest, token))
      throw Error(path, place, "expected " + std::to_string(size) + " vertex indices", line_number,
                  1);
    long long index = 0;
    if (!parse_integer(token, index))
      throw Error(path, place, "expected a vertex index, found '" + std::string(token) + "'",
                  line_number, column_of(line, token));
    if (index < 0 || index >= vertex_count)
      throw Error(path, place,
                  "vertex index " + std::to_string(index) + " is out of range (the file has " +
                      std::to_string(vertex_count) + " vertices)",
                  line_number, column_of(line, token));
    mesh.add_index(static_cast<std::uint32_t>(index));
  }
  mesh.end_face();
}

}  // namespace

Mesh read_off(const std::string& path, std::string_view text) {
  LineScanner lines(text);
  const OffHeader header = read_off_header(path, lines);
  MeshBuilder mesh(path);
  // Reserve no more than the text can hold, so a lying header cannot make us allocate gigabytes.
  mesh.reserve_vertices(std::min<long long>(header.vertex_count, text.size() / 6));
  std::string_view line;
  for (long long v = 0; v < header.vertex_count; ++v) {
    if (!next_content_line(lines, line))
      throw Error(path, "",
                  "the file is truncated: the header says " + std::to_string(header.vertex_count) +
                      " vertices, it ends after " + std::to_string(v),
                  lines.line_number(), 1);
    mesh.add_vertex(read_off_vertex(path, line, lines.line_number(), v, header.homogeneous));
  }
  mesh.reserve_faces(std::min<long long>(header.face_count, text.size() / 6));
  for (long long f = 0; f < header.face_count; ++f) {
    if (!next_content_line(lines, line))
      throw Error(path, "",
                  "the file is truncated: the header says " + std::to_string(header.face_count) +
                      " faces, it ends after " + std::to_string(f),
                  lines.line_number(), 1);
    read_off_face(path, line, lines.line_number(), f, header.vertex_count, mesh);
  }
  return mesh.finish(false);
}

}  // namespace autorig::mesh_readers

// read_mesh: picks the plain-geometry reader by extension and checks what every reader guarantees.
//
// Why most readers are our own and not OpenMesh's (OpenMesh 9.0, Debian 12), found by feeding its
// readers small files through a recording OpenMesh::IO::BaseImporter:
// - OBJ: a "v" line that does not parse (a NaN, two coordinates) is skipped, so every later vertex
//   is renumbered; a face with a repeated index is dropped or loses the repeat.
// - OFF: a truncated file or a bad number is reported as success, with faces built from
//   uninitialised memory; a comment line in the header breaks the counts.
// - STL: vertices are merged by position and degenerate facets dropped, so the file's vertices
//   are not recoverable.
// - PLY: faithful (faces passed as written, binary truncation detected), except that a bad
//   number in an ASCII file silently reads as 0.
// And any reader into an OpenMesh PolyMesh refuses faces that would make a complex edge or vertex,
// or duplicates their vertices at the end. So every reader is our own (mesh_readers.h): OBJ, OFF
// and STL are small text or fixed-layout formats, and the PLY reader, which had to parse the
// header and walk the body to check them anyway, decodes the body in the same pass
// (ply_reader.cpp). No reader builds topology, so no face is refused and no vertex duplicated.
#include "skinning/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/mesh_readers.h"

namespace autorig {

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".off" && ext != ".stl" && ext != ".ply")
    throw Error(
        path, "",
        "unknown mesh format '" + ext + "' (expected .obj, .ply, .off, .stl, .gltf, .glb or .fbx)");
  std::string bytes = read_file(path);
  Mesh mesh;
  if (ext == ".obj")
    mesh = mesh_readers::read_obj(path, bytes);
  else if (ext == ".off")
    mesh = mesh_readers::read_off(path, bytes);
  else if (ext == ".stl")
    mesh = mesh_readers::read_stl(path, bytes);
  else
    mesh = mesh_readers::read_ply(path, bytes);
  mesh.file = path;
  check_mesh(mesh);
  return mesh;
}

void check_mesh(const Mesh& mesh) {
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    if (!mesh.positions[v].allFinite())
      throw Error(mesh.file, "vertex " + std::to_string(v),
                  "the position is not finite (NaN or infinity)");
  if (!mesh.object.empty() && mesh.object.size() != mesh.positions.size())
    throw Error(mesh.file, "", "the object list does not cover every vertex");
  if (mesh.face_count() == 0) throw Error(mesh.file, "", "the mesh has no faces");
  if (mesh.face_start.front() != 0 || mesh.face_start.back() != mesh.face_vertices.size())
    throw Error(mesh.file, "", "the face list is inconsistent");
  const std::size_t vertex_count = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::uint32_t begin = mesh.face_start[f], end = mesh.face_start[f + 1];
    if (end < begin || end - begin < 3)
      throw Error(mesh.file, "face " + std::to_string(f), "a face needs at least 3 vertices");
    for (std::uint32_t i = begin; i < end; ++i)
      if (mesh.face_vertices[i] >= vertex_count)
        throw Error(mesh.file, "face " + std::to_string(f),
                    "vertex index " + std::to_string(mesh.face_vertices[i]) +
                        " is out of range (the mesh has " + std::to_string(vertex_count) +
                        " vertices)");
  }
}

}  // namespace autorig

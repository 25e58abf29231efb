// Mesh: the geometry the rigid-skin stage works on, as plain arrays (after meshoptimizer). Vertices
// stay in the input file's order and count, so weights map back one to one; faces are polygons of
// any size (3 or more indices), stored flat, and every reader fills it directly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace autorig {

using Vec3f = Eigen::Vector3f;

struct Mesh {
  std::string file;              // where it came from, for messages
  std::vector<Vec3f> positions;  // one per input vertex, in the input's order
  std::vector<std::uint32_t>
      face_start;  // face f uses face_vertices[face_start[f] .. face_start[f+1])
  std::vector<std::uint32_t> face_vertices;
  // Which object (glTF mesh node, OBJ object) each vertex belongs to: welding never joins two
  // objects. Empty means one object.
  std::vector<std::uint32_t> object;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t face_count() const { return face_start.empty() ? 0 : face_start.size() - 1; }
  std::uint32_t object_of(std::size_t v) const { return object.empty() ? 0 : object[v]; }
  // Appends a face; indices must be valid vertex indices.
  void add_face(std::initializer_list<std::uint32_t> vertices);
  void add_face(const std::uint32_t* vertices, std::size_t count);
};

}  // namespace autorig

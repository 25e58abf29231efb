#include "skinning/mesh.h"

namespace autorig {

void Mesh::add_face(std::initializer_list<std::uint32_t> vertices) {
  add_face(vertices.begin(), vertices.size());
}

void Mesh::add_face(const std::uint32_t* vertices, std::size_t count) {
  if (face_start.empty()) face_start.push_back(0);
  face_vertices.insert(face_vertices.end(), vertices, vertices + count);
  face_start.push_back(static_cast<std::uint32_t>(face_vertices.size()));
}

}  // namespace autorig

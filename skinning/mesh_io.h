// Mesh readers for plain geometry: OBJ, PLY, OFF and STL, all parsed here (mesh_io.cpp says why
// not through OpenMesh). The result keeps the file's vertices in the file's order and count, and
// every face as the file has it, non-manifold edges included. Bad files (missing, truncated, wrong
// magic, indices out of range, NaN positions, no faces) throw Error naming the file and the place.
// STL is a triangle soup: its vertices are three per facet, in file order (facet f has vertices
// 3f, 3f+1, 3f+2), even where facets share a corner; shells weld them.
#pragma once

#include <string>

#include "skinning/mesh.h"

namespace autorig {

// Picks the reader by extension: .obj, .ply, .off or .stl; any other is an Error. Skinned files
// (.gltf, .glb, .fbx) are read_input_mesh's (pipeline.h), which calls this for the others.
Mesh read_mesh(const std::string& path);

// Checks what every reader guarantees: finite positions, face indices in range, at least one face.
void check_mesh(const Mesh& mesh);

}  // namespace autorig

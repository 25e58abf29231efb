// Mesh readers for plain geometry: OBJ, PLY, OFF and STL, through OpenMesh. The result keeps the
// file's vertices in the file's order and count; faces OpenMesh refuses (non-manifold edges, or
// vertices it would duplicate) are kept as they are in the file. Bad files (missing, truncated,
// wrong magic, indices out of range, NaN positions, no faces) throw Error naming the file and
// the place. STL is a triangle soup: its vertices are three per facet, in file order (facet f has
// vertices 3f, 3f+1, 3f+2), even where facets share a corner; shells weld them. (Only PLY goes
// through OpenMesh's reader; OBJ, OFF and STL are parsed here: mesh_io.cpp says why.)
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

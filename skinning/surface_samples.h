// What the bone_fit strategy measures a shell by: its faces, points sampled over its surface
// (each weighted by the area it stands for, so that vertex density does not vote), and its vertex
// box. Plain functions of the mesh and its shells.
#pragma once

#include <cstdint>
#include <vector>

#include "framework/math.h"
#include "skinning/mesh.h"
#include "skinning/shells.h"
#include "skinning/spatial_grid.h"

namespace autorig::bone_fit {

// The diagonal of the box of every vertex position (the referee's model size); 0 with no vertex.
double model_size(const Mesh& mesh);

// The shells' faces, grouped by shell (a face's vertices all share its first vertex's shell).
struct ShellFaces {
  std::vector<std::uint32_t> start, faces;  // shell s has faces[start[s] .. start[s+1])
};
ShellFaces group_faces(const Mesh& mesh, const Shells& shells);

// The box of a shell's vertices.
Box shell_box(const Mesh& mesh, const Shells& shells, std::size_t shell);

struct SurfaceSamples {
  std::vector<Vec3> points;
  std::vector<double> weights;  // the area each point stands for (1 each for a shell of no area)
  double total_weight = 0;
  Vec3 centroid = Vec3::Zero();  // weighted
  double spread = 0;  // the weighted mean distance from the centroid (rho): every bone's mean
                      // distance lies within its distance from the centroid +- rho
};

// The surface samples of a shell: each triangle (faces are fans from their first vertex) split
// into k x k similar triangles, k = ceil(longest edge / spacing) capped at 8, a sample at each
// small triangle's centroid weighted by its area. A shell with no area samples its vertices,
// weight 1 each. `out`'s buffers are reused.
void sample_surface(const Mesh& mesh, const Shells& shells, const ShellFaces& faces,
                    std::size_t shell, double spacing, SurfaceSamples& out);

}  // namespace autorig::bone_fit

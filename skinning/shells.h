// Shells: the connected pieces of a mesh after welding the vertices of one object that share a
// position (exporters split vertices at UV and normal seams; such a split is not a shell). The
// definitions are the referee's (../shared/referee/README.md): positions are welded when they
// round to the same cell of (tolerance x bounding-box diagonal), per object; a vertex no face uses
// belongs to no shell. Linear in the mesh size.
#pragma once

#include <cstdint>
#include <vector>

#include "skinning/mesh.h"

namespace autorig {

struct Shells {
  std::vector<std::int32_t> shell_of;  // per input vertex; -1 for a vertex no face uses
  std::vector<std::uint32_t>
      weld;  // per input vertex: the first input vertex at its welded position
  std::vector<std::uint32_t> start;    // shell s has members[start[s] .. start[s+1])
  std::vector<std::uint32_t> members;  // input vertex indices, ascending within a shell
  // Shells are numbered by their lowest input vertex, so the numbering is stable for a file.
  std::size_t count() const { return start.empty() ? 0 : start.size() - 1; }
  std::size_t size(std::size_t s) const { return start[s + 1] - start[s]; }
};

Shells find_shells(const Mesh& mesh, double relative_tolerance = 1e-6);

// The shells (indices into `shells`, found with the same tolerance) in the referee's numbering
// (shells.py): welded positions numbered in the sorted order of their cells (x, y, z, object),
// a union-find over them face by face in which each face's later vertices join the first one's
// root, and the shells in the order of their roots. The referee's random sampling visits shells
// in this order, so `eval` needs it to sample the same vertices.
std::vector<std::uint32_t> referee_shell_order(const Mesh& mesh, const Shells& shells,
                                               double relative_tolerance = 1e-6);

}  // namespace autorig

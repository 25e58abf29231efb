// Weights: per vertex, the joints that move it and how much. Rigid skinning gives each vertex one
// joint at weight 1, but the type is general (imported answer keys are smooth). Always one entry
// list per input vertex, in the input's order; each list sums to 1.
#pragma once

#include <cstdint>
#include <vector>

namespace autorig {

struct Influence {
  int joint;     // skeleton index
  float weight;  // in (0, 1]
};

struct Weights {
  // Vertex v's influences are influences[start[v] .. start[v+1]).
  std::vector<std::uint32_t> start;
  std::vector<Influence> influences;

  std::size_t vertex_count() const { return start.empty() ? 0 : start.size() - 1; }
  // One joint per vertex, weight 1 (a negative joint leaves that vertex with no influence).
  static Weights rigid(const std::vector<int>& joint_of_vertex);
};

}  // namespace autorig

#include "skinning/weights.h"

namespace autorig {

Weights Weights::rigid(const std::vector<int>& joint_of_vertex) {
  Weights out;
  out.start.reserve(joint_of_vertex.size() + 1);
  out.influences.reserve(joint_of_vertex.size());
  out.start.push_back(0);
  for (int joint : joint_of_vertex) {
    if (joint >= 0) out.influences.push_back({joint, 1.0f});
    out.start.push_back(static_cast<std::uint32_t>(out.influences.size()));
  }
  return out;
}

}  // namespace autorig

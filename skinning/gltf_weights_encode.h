// Internal to skinning/: the JOINTS_n / WEIGHTS_n attribute data both glTF writers write, from
// Weights (skinning/weights.h). Each vertex's influences are merged by joint (a joint twice is
// invalid glTF), normalised to floats that sum to exactly 1, and spread over as many sets of four
// as the vertex with the most influences needs; joints are one byte per index while a skin has
// at most 256 joints, else two (65536 at most).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "skinning/gltf_document.h"
#include "skinning/weights.h"

namespace autorig::gltf_detail {

// Checks that `weights` has one valid entry list per vertex: every vertex has a joint of the
// skeleton, every weight is a positive number. Throws Error naming `path` and the vertex.
void check_weights(const Weights& weights, std::size_t vertex_count, std::size_t joint_count,
                   const std::string& path);

// The JOINTS_k / WEIGHTS_k data of vertices [first, first + count): joints as `local[joint]`
// (skin-local indices), one byte or two per index; weights as floats summing to 1.
struct SkinAttributes {
  std::vector<std::vector<unsigned char>> joints, weights;
  int joint_type = kUnsignedByte;
};

// `bytes`: one byte per joint index (the skin has at most 256 joints), else two.
SkinAttributes encode(const Weights& weights, std::size_t first, std::size_t count,
                      const std::vector<int>& local, bool bytes);

}  // namespace autorig::gltf_detail

// JOINTS_n / WEIGHTS_n encoding (gltf_weights_encode.h).
#include "skinning/gltf_weights_encode.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

#include "framework/error.h"
#include "skinning/big_arrays.h"

namespace autorig::gltf_detail {

void check_weights(const Weights& weights, std::size_t vertex_count, std::size_t joint_count,
                   const std::string& path) {
  if (weights.vertex_count() != vertex_count || weights.start.front() != 0 ||
      weights.start.back() != weights.influences.size())
    throw Error(path, "",
                "the weights cover " + std::to_string(weights.vertex_count()) +
                    " vertices, the mesh has " + std::to_string(vertex_count));
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (weights.start[v + 1] < weights.start[v])
      throw Error(path, "vertex " + std::to_string(v), "broken weight list");
    if (weights.start[v + 1] == weights.start[v])
      throw Error(path, "vertex " + std::to_string(v),
                  "the vertex has no joint (every vertex needs one)");
    for (std::uint32_t i = weights.start[v]; i < weights.start[v + 1]; ++i) {
      const Influence& inf = weights.influences[i];
      if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= joint_count)
        throw Error(path, "vertex " + std::to_string(v),
                    "joint " + std::to_string(inf.joint) + " is not in the skeleton");
      if (!std::isfinite(inf.weight) || !(inf.weight > 0))
        throw Error(path, "vertex " + std::to_string(v), "a weight must be a positive number");
    }
  }
}

namespace {

std::size_t max_influences(const Weights& weights, std::size_t first, std::size_t count) {
  std::size_t most = 1;
  for (std::size_t v = first; v < first + count; ++v)
    most = std::max<std::size_t>(most, weights.start[v + 1] - weights.start[v]);
  return most;
}

// (skin-local joint, weight), one entry per joint.
using MergedInfluences = std::vector<std::pair<std::uint32_t, double>>;

// Vertex v's influences merged by skin-local joint into `merged`; returns their weights' sum.
double merge_by_joint(const Weights& weights, std::size_t v, const std::vector<int>& local,
                      MergedInfluences& merged) {
  merged.clear();
  double sum = 0;
  for (std::uint32_t i = weights.start[v]; i < weights.start[v + 1]; ++i) {
    const Influence& inf = weights.influences[i];
    auto index = static_cast<std::uint32_t>(local[inf.joint]);
    auto same =
        std::find_if(merged.begin(), merged.end(), [&](const auto& m) { return m.first == index; });
    if (same != merged.end())
      same->second += inf.weight;  // a joint twice is invalid glTF: add them up
    else
      merged.emplace_back(index, inf.weight);
    sum += inf.weight;
  }
  return sum;
}

// Writes vertex v's (the v-th of the range) merged influences into `out`, weights divided by
// `sum`.
void write_vertex(SkinAttributes& out, std::size_t v, const MergedInfluences& merged, double sum,
                  bool bytes) {
  const std::size_t index_size = bytes ? 1 : 2;
  float written = 0, largest = -1;
  std::size_t largest_slot = 0;
  for (std::size_t slot = 0; slot < merged.size(); ++slot) {
    const std::size_t set = slot / 4, lane = slot % 4;
    const std::uint32_t index = merged[slot].first;
    unsigned char* j = out.joints[set].data() + (v * 4 + lane) * index_size;
    j[0] = static_cast<unsigned char>(index & 0xFF);
    if (!bytes) j[1] = static_cast<unsigned char>(index >> 8);
    const float w = static_cast<float>(merged[slot].second / sum);
    std::memcpy(out.weights[set].data() + (v * 4 + lane) * 4, &w, 4);
    written += w;
    if (w > largest) {
      largest = w;
      largest_slot = slot;
    }
  }
  if (written != 1.0f) {  // put the rounding on the largest weight, so the floats sum to 1
    const float w = largest + (1.0f - written);
    std::memcpy(out.weights[largest_slot / 4].data() + (v * 4 + largest_slot % 4) * 4, &w, 4);
  }
}

}  // namespace

SkinAttributes encode(const Weights& weights, std::size_t first, std::size_t count,
                      const std::vector<int>& local, bool bytes) {
  SkinAttributes out;
  out.joint_type = bytes ? kUnsignedByte : kUnsignedShort;
  const std::size_t sets = (max_influences(weights, first, count) + 3) / 4;
  const std::size_t index_size = bytes ? 1 : 2;
  out.joints.resize(sets);
  out.weights.resize(sets);
  for (std::size_t k = 0; k < sets; ++k) {
    reserve_big(out.joints[k], count * 4 * index_size);
    out.joints[k].resize(count * 4 * index_size, 0);
    reserve_big(out.weights[k], count * 16);
    out.weights[k].resize(count * 16, 0);
  }
  MergedInfluences merged;
  for (std::size_t v = 0; v < count; ++v) {
    const double sum = merge_by_joint(weights, first + v, local, merged);
    write_vertex(out, v, merged, sum, bytes);
  }
  return out;
}

}  // namespace autorig::gltf_detail

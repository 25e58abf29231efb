// SegmentBlocker (segment_blocker.h): a median-split box hierarchy, walked with a slab test per
// box and a Moller-Trumbore test per triangle.
#include "skinning/segment_blocker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autorig {

namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr int kMaxDepth = 48;  // a median split halves the count, so this is never reached

// Whether the segment from + t * dir, t in [0, 1], meets the box.
bool meets(const Vec3& lo, const Vec3& hi, const Vec3& from, const Vec3& dir) {
  double t0 = 0, t1 = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-300) {
      if (from[a] < lo[a] || from[a] > hi[a]) return false;
      continue;
    }
    double near = (lo[a] - from[a]) / dir[a], far = (hi[a] - from[a]) / dir[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

SegmentBlocker::SegmentBlocker(const std::vector<Vec3>& positions,
                               const std::vector<std::array<std::uint32_t, 3>>& triangles)
    : positions_(positions), triangles_(triangles) {
  order_.resize(triangles.size());
  centre_.resize(triangles.size());
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    order_[t] = t;
    centre_[t] =
        (positions[triangles[t][0]] + positions[triangles[t][1]] + positions[triangles[t][2]]) /
        3.0;
  }
  if (!triangles.empty()) {
    nodes_.reserve(2 * triangles.size() / kLeafSize + 1);
    build(0, static_cast<std::uint32_t>(triangles.size()), 0);
  }
  centre_.clear();
  centre_.shrink_to_fit();
}

std::uint32_t SegmentBlocker::build(std::uint32_t first, std::uint32_t count, int depth) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t k = first; k < first + count; ++k)
    for (std::uint32_t v : triangles_[order_[k]]) {
      lo = lo.cwiseMin(positions_[v]);
      hi = hi.cwiseMax(positions_[v]);
    }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafSize || depth >= kMaxDepth) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  const Vec3 extent = hi - lo;
  if (extent[1] > extent[axis]) axis = 1;
  if (extent[2] > extent[axis]) axis = 2;
  const std::uint32_t half = count / 2;
  std::nth_element(
      order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
      [&](std::uint32_t a, std::uint32_t b) { return centre_[a][axis] < centre_[b][axis]; });
  const std::uint32_t left = build(first, half, depth + 1);
  const std::uint32_t right = build(first + half, count - half, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double SegmentBlocker::crossing(const Vec3& from, const Vec3& dir, std::uint32_t triangle,
                                double skip) const {
  const auto& t = triangles_[triangle];
  const Vec3& a = positions_[t[0]];
  const Vec3 e1 = positions_[t[1]] - a, e2 = positions_[t[2]] - a;
  const Vec3 h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return 2;  // parallel, or a degenerate triangle
  const double inv = 1 / det;
  const Vec3 s = from - a;
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return 2;
  const Vec3 q = s.cross(e1);
  const double v = inv * dir.dot(q);
  if (v < 0 || u + v > 1) return 2;
  const double along = inv * e2.dot(q);
  return along > skip && along < 1 - 1e-6 ? along : 2;
}

// Calls visit(triangle) for each triangle in a leaf whose box the segment meets, until visit
// returns true.
template <class Visit>
void SegmentBlocker::walk(const Vec3& from, const Vec3& dir, Visit&& visit) const {
  if (nodes_.empty()) return;
  // Each step takes one node off and puts at most two on, down at most kMaxDepth levels.
  std::array<std::uint32_t, 2 * kMaxDepth + 2> stack;
  std::size_t size = 0;
  stack[size++] = 0;
  while (size > 0) {
    const Node& node = nodes_[stack[--size]];
    if (!meets(node.lo, node.hi, from, dir)) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
        if (visit(order_[k])) return;
      continue;
    }
    stack[size++] = node.left;
    stack[size++] = node.right;
  }
}

bool SegmentBlocker::blocked(const Vec3& from, const Vec3& to, double skip) const {
  const Vec3 dir = to - from;
  bool found = false;
  walk(from, dir, [&](std::uint32_t t) { return found = crossing(from, dir, t, skip) <= 1; });
  return found;
}

double SegmentBlocker::first_crossing(const Vec3& from, const Vec3& to, double skip,
                                      std::size_t* count) const {
  const Vec3 dir = to - from;
  std::vector<double> at;
  walk(from, dir, [&](std::uint32_t t) {
    const double c = crossing(from, dir, t, skip);
    if (c <= 1) at.push_back(c);
    return false;
  });
  std::sort(at.begin(), at.end());
  if (count) {
    // A segment through an edge or a vertex meets each triangle there at the same place: one
    // crossing of the surface.
    *count = 0;
    for (std::size_t k = 0; k < at.size(); ++k)
      if (k == 0 || at[k] - at[k - 1] > 1e-9) ++*count;
  }
  return at.empty() ? 1.0 : at.front();
}

}  // namespace autorig

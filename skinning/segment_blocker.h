// SegmentBlocker: whether a straight segment crosses a triangle soup, for bone heat's visibility
// test (smooth_weights.cpp: a vertex takes heat from a bone only where the segment from the vertex
// to the bone stays inside the surface). A bounding volume hierarchy over the triangles: boxes
// split at the median of their longest axis, a few triangles to a leaf. Built once, then only
// read: a query keeps no state, so queries may run side by side.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "framework/math.h"

namespace autorig {

class SegmentBlocker {
 public:
  SegmentBlocker(const std::vector<Vec3>& positions,
                 const std::vector<std::array<std::uint32_t, 3>>& triangles);

  // Whether the segment from `from` to `to` crosses a triangle at a parameter in
  // (`skip`, 1 - 1e-6): a vertex on the surface passes `skip` > 0 so that its own triangles,
  // which it lies on, do not block it.
  bool blocked(const Vec3& from, const Vec3& to, double skip) const;
  // The least parameter in (`skip`, 1) at which the segment crosses a triangle, or 1 when none.
  // `count`, when given, gets the number of crossings in (`skip`, 1), those at one place (an edge
  // or a vertex that the segment passes through) counted once.
  double first_crossing(const Vec3& from, const Vec3& to, double skip,
                        std::size_t* count = nullptr) const;

 private:
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0, count = 0;  // a leaf: triangles order_[first, first + count)
    std::uint32_t left = 0, right = 0;   // an inner node (count == 0): its children
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, int depth);
  // Where the segment from + t * dir, t in (skip, 1), crosses the triangle: t, or 2 when it does
  // not.
  double crossing(const Vec3& from, const Vec3& dir, std::uint32_t triangle, double skip) const;
  template <class Visit>
  void walk(const Vec3& from, const Vec3& dir, Visit&& visit) const;

  const std::vector<Vec3>& positions_;
  const std::vector<std::array<std::uint32_t, 3>>& triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Vec3> centre_;  // per triangle, while building
  std::vector<Node> nodes_;
};

}  // namespace autorig

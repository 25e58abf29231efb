// Distances from points to a triangle surface, as the referee measures them
// (../shared/referee/deform.py, point_triangle_distance): the closest point of a triangle by its
// vertex, edge and face regions (Ericson's construction), with the referee's order where regions
// meet and its guards against zero denominators, so that the same points give the same figures.
// TriangleTree answers "how far is the nearest triangle" without testing every triangle: a
// bounding-volume hierarchy over the triangles, searched nearest box first.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "framework/math.h"

namespace autorig {

// The distance from p to the triangle (a, b, c).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

using Triangle = std::array<std::uint32_t, 3>;

class TriangleTree {
 public:
  // The triangles index `positions`; both are kept by reference and must outlive the tree.
  TriangleTree(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles);

  // The distance from p to the nearest triangle when that is more than `enough`; otherwise some
  // distance at most `enough` (the search stops at the first triangle that close). With no
  // triangle, infinity.
  double nearest(const Vec3& p, double enough = -1) const;

 private:
  struct Node {
    Vec3 lo, hi;
    std::uint32_t first = 0, count = 0;  // a leaf's triangles: order_[first .. first+count)
    std::uint32_t left = 0, right = 0;   // an inner node's children (count == 0)
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centres);
  const std::vector<Vec3>& positions_;
  const std::vector<Triangle>& triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace autorig

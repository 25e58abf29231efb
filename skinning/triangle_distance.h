// Distances from points to a triangle surface, as the referee measures them
// (../shared/referee/deform.py, point_triangle_distance): the closest point of a triangle by its
// vertex, edge and face regions (Ericson's construction), with the referee's order where regions
// meet and its guards against zero denominators, so that the same points give the same figures.
// TriangleTree answers "how far is the nearest triangle" without testing every triangle: a
// bounding-volume hierarchy over the triangles, searched nearest box first. It also answers
// whether a segment crosses the surface, and where first (bone heat's visibility test and where a
// bone leaves the skin, smooth_weights.cpp), walking only the boxes the segment meets.
#pragma once

#include <array>
#include <cstddef>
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
    std::uint32_t first = 0, count = 0;  // a leaf's triangles: order_[first .. first+count)
    std::uint32_t left = 0, right = 0;   // an inner node's children (count == 0)
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<Vec3>& centres);
  // Where the segment from + t * dir, t in (skip, 1 - 1e-6), crosses the triangle: t, or 2 when
  // it does not (Moller-Trumbore).
  double crossing(const Vec3& from, const Vec3& dir, std::uint32_t triangle, double skip) const;
  // Calls visit(triangle) on the triangles of each leaf whose box the segment meets, until visit
  // returns true.
  template <class Visit>
  void walk(const Vec3& from, const Vec3& dir, Visit&& visit) const;
  const std::vector<Vec3>& positions_;
  const std::vector<Triangle>& triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace autorig

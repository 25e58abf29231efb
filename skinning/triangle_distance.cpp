// The referee's point-to-triangle distance and a bounding-volume hierarchy to find the nearest
// triangle and the triangles a segment crosses (see triangle_distance.h).
#include "skinning/triangle_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autorig {
namespace {

constexpr double kTiny = 1e-300;  // the referee's stand-in for a zero denominator
constexpr std::uint32_t kLeafSize = 4;

double dot3(const Vec3& a, const Vec3& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

double guarded(double d) {
  return d == 0 ? kTiny : d;
}

Vec3 on_edge(const Vec3& x, const Vec3& y, double t) {
  return x + (y - x) * std::clamp(t, 0.0, 1.0);
}

double box_distance_squared(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  double d = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d += e * e;
  }
  return d;
}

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

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a, bp = p - b, cp = p - c;
  const double d1 = dot3(ab, ap), d2 = dot3(ac, ap), d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  const double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  const double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
  // The referee writes every region's point in turn, the later ones over the earlier: the vertex
  // regions c, b, a win over the edges bc, ac, ab, which win over the face.
  Vec3 q;
  if (d6 >= 0 && d5 <= d6) {
    q = c;
  } else if (d3 >= 0 && d4 <= d3) {
    q = b;
  } else if (d1 <= 0 && d2 <= 0) {
    q = a;
  } else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    q = on_edge(b, c, (d4 - d3) / guarded((d4 - d3) + (d5 - d6)));
  } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    q = on_edge(a, c, d2 / guarded(d2 - d6));
  } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    q = on_edge(a, b, d1 / guarded(d1 - d3));
  } else {
    double den = va + vb + vc;
    if (std::abs(den) < kTiny) den = kTiny;
    q = a + ab * (vb / den) + ac * (vc / den);
  }
  const Vec3 d = p - q;
  return std::sqrt(dot3(d, d));
}

TriangleTree::TriangleTree(const std::vector<Vec3>& positions,
                           const std::vector<Triangle>& triangles)
    : positions_(positions), triangles_(triangles) {
  const auto n = static_cast<std::uint32_t>(triangles.size());
  order_.resize(n);
  std::vector<Vec3> centres(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    order_[t] = t;
    const Triangle& tri = triangles[t];
    centres[t] = (positions[tri[0]] + positions[tri[1]] + positions[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n > 0) build(0, n, centres);
}

std::uint32_t TriangleTree::build(std::uint32_t first, std::uint32_t count,
                                  std::vector<Vec3>& centres) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (std::uint32_t i = first; i < first + count; ++i) {
    for (std::uint32_t corner : triangles_[order_[i]]) {
      lo = lo.cwiseMin(positions_[corner]);
      hi = hi.cwiseMax(positions_[corner]);
    }
    clo = clo.cwiseMin(centres[order_[i]]);
    chi = chi.cwiseMax(centres[order_[i]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const std::uint32_t half = count / 2;
  auto begin = order_.begin() + first;
  std::nth_element(begin, begin + half, begin + count, [&](std::uint32_t a, std::uint32_t b) {
    return centres[a][axis] < centres[b][axis];
  });
  const std::uint32_t left = build(first, half, centres);
  const std::uint32_t right = build(first + half, count - half, centres);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double TriangleTree::nearest(const Vec3& p, double enough) const {
  double best = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  std::vector<std::pair<double, std::uint32_t>> stack;  // (box distance squared, node)
  stack.push_back({0.0, 0});
  while (!stack.empty()) {
    const auto [box, index] = stack.back();
    stack.pop_back();
    if (box > best * best) continue;
    const Node& node = nodes_[index];
    if (node.count == 0) {
      const double dl = box_distance_squared(p, nodes_[node.left].lo, nodes_[node.left].hi);
      const double dr = box_distance_squared(p, nodes_[node.right].lo, nodes_[node.right].hi);
      // The nearer child goes on top.
      if (dl < dr) {
        stack.push_back({dr, node.right});
        stack.push_back({dl, node.left});
      } else {
        stack.push_back({dl, node.left});
        stack.push_back({dr, node.right});
      }
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const Triangle& t = triangles_[order_[i]];
      best = std::min(
          best, point_triangle_distance(p, positions_[t[0]], positions_[t[1]], positions_[t[2]]));
      if (best <= enough) return best;
    }
  }
  return best;
}

double TriangleTree::crossing(const Vec3& from, const Vec3& dir, std::uint32_t triangle,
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

template <class Visit>
void TriangleTree::walk(const Vec3& from, const Vec3& dir, Visit&& visit) const {
  if (nodes_.empty()) return;
  // The median split halves a node's triangles, so the tree is at most 33 levels deep for 2^32
  // of them; each step takes one node off and puts at most two on.
  std::array<std::uint32_t, 64> stack;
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

bool TriangleTree::blocked(const Vec3& from, const Vec3& to, double skip) const {
  const Vec3 dir = to - from;
  bool found = false;
  walk(from, dir, [&](std::uint32_t t) { return found = crossing(from, dir, t, skip) <= 1; });
  return found;
}

double TriangleTree::first_crossing(const Vec3& from, const Vec3& to, double skip,
                                    std::size_t* count) const {
  const Vec3 dir = to - from;
  std::vector<double> at;
  walk(from, dir, [&](std::uint32_t t) {
    const double c = crossing(from, dir, t, skip);
    if (c <= 1) at.push_back(c);
    return false;
  });
  if (at.empty()) {
    if (count) *count = 0;
    return 1.0;
  }
  if (!count) return *std::min_element(at.begin(), at.end());
  std::sort(at.begin(), at.end());
  // A segment through an edge or a vertex meets each triangle there at the same place: one
  // crossing of the surface.
  *count = 0;
  for (std::size_t k = 0; k < at.size(); ++k)
    if (k == 0 || at[k] - at[k - 1] > 1e-9) ++*count;
  return at.front();
}

}  // namespace autorig

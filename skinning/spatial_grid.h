// BoxGrid: finds the axis-aligned boxes that meet a given box without testing every pair. It is
// a uniform grid over all the boxes: cells are at least the median box's size and no more than
// about eight per box (at most 1024 a side); each box is listed in every cell it covers, except
// a box that would cover more than kMaxCellsPerBox cells, which every query tests instead. Two
// boxes meet when, along every axis, they overlap or lie within `tolerance` of each other.
// Built once, then only read: a query keeps no state, so queries may run side by side.
// (The weld in shells.cpp hashes the cells of single positions instead: it needs the referee's
// exact rounding of each position and finds equal cells, not overlapping boxes.)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framework/math.h"

namespace autorig {

struct Box {
  Vec3 lo, hi;  // lo <= hi on every axis
};

// Whether the box holds the point (its faces included).
inline bool contains(const Box& box, const Vec3& p) {
  return (p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all();
}

class BoxGrid {
 public:
  static constexpr std::size_t kMaxCellsPerBox = 64;
  static constexpr std::size_t kNone = ~std::size_t{0};

  // The boxes are copied; `tolerance` (>= 0, in model units) also keeps cells from being empty.
  BoxGrid(std::vector<Box> boxes, double tolerance);

  // Every box that meets `query`, in increasing index order, leaving out box `skip` (the query's
  // own index when it is one of the boxes).
  std::vector<std::size_t> meeting(const Box& query, std::size_t skip = kNone) const;
  // Every other box that meets box `index`, in increasing index order.
  std::vector<std::size_t> meeting(std::size_t index) const {
    return meeting(boxes_[index], index);
  }

  std::size_t size() const { return boxes_.size(); }
  const Box& box(std::size_t index) const { return boxes_[index]; }
  // Whether box `a` meets box `b` (the test every query makes).
  bool meet(const Box& a, const Box& b) const;

 private:
  using CellRange = std::array<long, 6>;  // first x, y, z cell, then last x, y, z (inclusive)
  CellRange cell_range(const Box& box) const;
  long cell_of(double x, int axis) const;
  std::size_t cell_index(long x, long y, long z) const;
  void list_boxes_in_cells();

  std::vector<Box> boxes_;
  double tolerance_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1;
  std::array<long, 3> dims_{1, 1, 1};
  std::vector<CellRange> ranges_;          // per box
  std::vector<std::uint32_t> cell_start_;  // cell c lists cell_items_[cell_start_[c] ..)
  std::vector<std::uint32_t> cell_items_;
  std::vector<std::uint32_t> large_;  // the boxes no cell lists
};

}  // namespace autorig

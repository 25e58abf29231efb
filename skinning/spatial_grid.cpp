// BoxGrid (spatial_grid.h): cells sized from the boxes, each box listed in the cells it covers.
#include "skinning/spatial_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autorig {
namespace {

constexpr long kMaxCellsPerAxis = 1024;

// The cell size: at least the median box's largest extent, and no more cells than about eight a
// box.
double cell_size(const std::vector<Box>& boxes, const Vec3& span, double tolerance) {
  std::vector<double> extents(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    extents[i] = (boxes[i].hi - boxes[i].lo).maxCoeff();
  const std::size_t middle = boxes.size() / 2;
  std::nth_element(extents.begin(), extents.begin() + static_cast<long>(middle), extents.end());
  const double per_box = std::cbrt(span.cwiseMax(Vec3::Constant(tolerance)).prod() /
                                   (8.0 * static_cast<double>(boxes.size())));
  return std::max({extents[middle], per_box, tolerance});
}

// x (in cells) as a cell index from 0 to `last`; NaN as 0. The double is capped before it becomes a
// long, so that a far-out box cannot overflow it.
long whole_cells(double x, long last) {
  if (!(x > 0)) return 0;
  return static_cast<long>(std::min(std::floor(x), static_cast<double>(last)));
}

}  // namespace

BoxGrid::BoxGrid(std::vector<Box> boxes, double tolerance)
    : boxes_(std::move(boxes)), tolerance_(tolerance) {
  if (!boxes_.empty()) {
    const double inf = std::numeric_limits<double>::infinity();
    Vec3 lo = Vec3::Constant(inf), hi = -lo;
    for (const Box& b : boxes_) {
      lo = lo.cwiseMin(b.lo);
      hi = hi.cwiseMax(b.hi);
    }
    origin_ = lo;
    cell_ = cell_size(boxes_, hi - lo, tolerance_);
    if (!(cell_ > 0)) cell_ = 1;  // boxes that are all one point, with no tolerance
    for (int k = 0; k < 3; ++k)
      dims_[k] = whole_cells((hi[k] - lo[k]) / cell_, kMaxCellsPerAxis - 1) + 1;
  }
  list_boxes_in_cells();
}

long BoxGrid::cell_of(double x, int axis) const {
  return whole_cells((x - origin_[axis]) / cell_, dims_[axis] - 1);
}

BoxGrid::CellRange BoxGrid::cell_range(const Box& box) const {
  CellRange r{};
  for (int k = 0; k < 3; ++k) {
    r[k] = cell_of(box.lo[k] - tolerance_, k);
    r[k + 3] = cell_of(box.hi[k] + tolerance_, k);
  }
  return r;
}

std::size_t BoxGrid::cell_index(long x, long y, long z) const {
  return (z * dims_[1] + y) * dims_[0] + x;
}

void BoxGrid::list_boxes_in_cells() {
  const std::size_t cell_count = dims_[0] * dims_[1] * dims_[2];
  ranges_.resize(boxes_.size());
  std::vector<char> listed(boxes_.size(), 0);
  cell_start_.assign(cell_count + 1, 0);
  auto for_cells = [&](const CellRange& r, auto&& f) {
    for (long z = r[2]; z <= r[5]; ++z)
      for (long y = r[1]; y <= r[4]; ++y)
        for (long x = r[0]; x <= r[3]; ++x) f(cell_index(x, y, z));
  };
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const CellRange& r = ranges_[i] = cell_range(boxes_[i]);
    const std::size_t covered = (r[3] - r[0] + 1) * (r[4] - r[1] + 1) * (r[5] - r[2] + 1);
    if (covered > kMaxCellsPerBox) {
      large_.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    listed[i] = 1;
    for_cells(r, [&](std::size_t c) { ++cell_start_[c + 1]; });
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(cell_start_[cell_count]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    if (listed[i])
      for_cells(ranges_[i],
                [&](std::size_t c) { cell_items_[fill[c]++] = static_cast<std::uint32_t>(i); });
}

bool BoxGrid::meet(const Box& a, const Box& b) const {
  return (a.lo.array() <= b.hi.array() + tolerance_).all() &&
         (a.hi.array() >= b.lo.array() - tolerance_).all();
}

std::vector<std::size_t> BoxGrid::meeting(const Box& query, std::size_t skip) const {
  std::vector<std::size_t> out;
  auto consider = [&](std::size_t i) {
    if (i != skip && meet(query, boxes_[i])) out.push_back(i);
  };
  const CellRange q = cell_range(query);
  for (long z = q[2]; z <= q[5]; ++z)
    for (long y = q[1]; y <= q[4]; ++y)
      for (long x = q[0]; x <= q[3]; ++x) {
        const std::size_t c = cell_index(x, y, z);
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          // A box is in every cell the two ranges share: take it in the first of them only.
          const CellRange& r = ranges_[cell_items_[k]];
          if (x == std::max(r[0], q[0]) && y == std::max(r[1], q[1]) && z == std::max(r[2], q[2]))
            consider(cell_items_[k]);
        }
      }
  for (std::uint32_t i : large_) consider(i);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace autorig

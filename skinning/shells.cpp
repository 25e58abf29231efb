// Shell finding: weld, then connected components, both linear in the mesh size.
//
// Welding follows the referee (../shared/referee/shells.py) exactly: a vertex's cell is
// round(position / (diagonal x tolerance)) per axis, in double precision, with the diagonal of the
// bounding box of all positions (1.0 for a mesh of one point); rounding is half to even, as
// numpy's. Two vertices of one object in the same cell are one welded vertex. The cells are hashed
// in an open-addressing table per part of the vertices (no sort, no per-vertex allocation);
// components are a union-find over the welded vertices of every face.
#include "skinning/shells.h"

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "framework/error.h"
#include "skinning/big_arrays.h"

namespace autorig {
namespace {

struct Cell {
  std::int64_t x, y, z;
  std::uint32_t object;
  bool operator==(const Cell& o) const {
    return x == o.x && y == o.y && z == o.z && object == o.object;
  }
};

std::uint64_t hash_cell(const Cell& c) {
  // splitmix64 over the four words: cheap and well mixed for neighbouring integer cells.
  auto mix = [](std::uint64_t h) {
    h += 0x9e3779b97f4a7c15ULL;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
  };
  std::uint64_t h = mix(static_cast<std::uint64_t>(c.x));
  h = mix(h ^ static_cast<std::uint64_t>(c.y));
  h = mix(h ^ static_cast<std::uint64_t>(c.z));
  return mix(h ^ c.object);
}

// Round to nearest, ties to even (numpy.round's rule), for the lifetime of the guard.
class RoundToNearest {
 public:
  RoundToNearest() : previous_(std::fegetround()) { std::fesetround(FE_TONEAREST); }
  ~RoundToNearest() { std::fesetround(previous_); }
  RoundToNearest(const RoundToNearest&) = delete;
  RoundToNearest& operator=(const RoundToNearest&) = delete;

 private:
  int previous_;
};

// The cell index along one axis; false when the position is too far out for 64 bits. Adding and
// subtracting 1.5 x 2^52 rounds to an integer in the current (nearest, ties to even) mode, the
// same as nearbyint and a good deal cheaper; larger values take nearbyint.
bool quantise(double value, double cell, std::int64_t& q) {
  const double x = value / cell;
  constexpr double magic = 6755399441055744.0;
  double r;
  if (std::abs(x) < 1e15)
    r = (x + magic) - magic;
  else
    r = std::nearbyint(x);
  constexpr double limit = 9.0e18;
  if (!(r > -limit && r < limit)) return false;
  q = static_cast<std::int64_t>(r);
  return true;
}

class UnionFind {
 public:
  UnionFind(std::uint32_t* parent, std::size_t n) : parent_(parent) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  // The smaller root wins, so trees stay shallow enough and the result does not depend on order.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b)
      parent_[b] = a;
    else
      parent_[a] = b;
  }

 private:
  std::uint32_t* parent_;
};

// The referee's cell size: tolerance x the diagonal of every position's bounding box (1.0 for a
// mesh of one point).
double weld_cell_size(const Mesh& mesh, double relative_tolerance) {
  Eigen::Vector3d lo = mesh.positions[0].cast<double>(), hi = lo;
  for (const Vec3f& p : mesh.positions) {
    Eigen::Vector3d d = p.cast<double>();
    lo = lo.cwiseMin(d);
    hi = hi.cwiseMax(d);
  }
  Eigen::Vector3d span = hi - lo;
  double diag = std::sqrt(span.x() * span.x() + span.y() * span.y() + span.z() * span.z());
  if (diag == 0) diag = 1.0;
  return diag * relative_tolerance;
}

// Vertex v's weld cell (under RoundToNearest); throws for a position that cannot be welded.
Cell weld_cell(const Mesh& mesh, double cell, std::size_t v) {
  const Vec3f& p = mesh.positions[v];
  Cell c{0, 0, 0, mesh.object_of(v)};
  if (!quantise(static_cast<double>(p.x()), cell, c.x) ||
      !quantise(static_cast<double>(p.y()), cell, c.y) ||
      !quantise(static_cast<double>(p.z()), cell, c.z))
    throw Error(mesh.file, "vertex " + std::to_string(v),
                "the position is not finite or too far out to weld");
  return c;
}

// The vertices partitioned by the top bits of their cell hash (one counting pass, one scatter:
// not a sort), so that each part fits a small open-addressing table in cache. A record is the
// hash's low half (the slot and a tag) and the vertex: two words of `records`. Within a part the
// vertices keep their input order.
struct Parts {
  std::vector<std::uint32_t> start;  // part q has records start[q] .. start[q+1]
  std::size_t largest = 0;           // the most records in one part
};

Parts partition_by_cell(const Mesh& mesh, double cell, std::vector<std::uint32_t>& records) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint64_t> hash;
  reserve_big(hash, n);
  hash.resize(n);
  for (std::size_t v = 0; v < n; ++v) hash[v] = hash_cell(weld_cell(mesh, cell, v));
  int part_bits = 0;
  while (part_bits < 20 && (n >> part_bits) > 2048) ++part_bits;
  const std::size_t parts = std::size_t{1} << part_bits;
  auto part_of = [&](std::uint64_t h) { return part_bits ? h >> (64 - part_bits) : 0; };
  Parts out;
  out.start.assign(parts + 1, 0);
  for (std::size_t v = 0; v < n; ++v) ++out.start[part_of(hash[v]) + 1];
  for (std::size_t q = 0; q < parts; ++q) {
    out.largest = std::max<std::size_t>(out.largest, out.start[q + 1]);
    out.start[q + 1] += out.start[q];
  }
  std::vector<std::uint32_t> fill(out.start.begin(), out.start.end() - 1);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t k = fill[part_of(hash[v])]++;
    records[2 * k] = static_cast<std::uint32_t>(hash[v]);
    records[2 * k + 1] = static_cast<std::uint32_t>(v);
  }
  return out;
}

// weld[v] for every vertex: the first vertex of its cell, found part by part in an
// open-addressing table. Two vertices of one cell: bitwise-equal positions of one object (a seam
// split) need no division; anything else compares cells.
void weld_parts(const Mesh& mesh, double cell, const Parts& parts,
                const std::vector<std::uint32_t>& records, std::vector<std::uint32_t>& weld) {
  auto same_cell = [&](std::uint32_t a, std::uint32_t b) {
    if (mesh.object_of(a) != mesh.object_of(b)) return false;
    if (mesh.positions[a] == mesh.positions[b]) return true;
    return weld_cell(mesh, cell, a) == weld_cell(mesh, cell, b);
  };
  std::size_t capacity = 16;
  while (capacity < 2 * parts.largest) capacity *= 2;
  const std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> table_tag(capacity), table_vertex(capacity);  // a part's cells
  for (std::size_t q = 0; q + 1 < parts.start.size(); ++q) {
    std::fill(table_vertex.begin(), table_vertex.end(), empty);
    for (std::uint32_t k = parts.start[q]; k < parts.start[q + 1]; ++k) {
      const std::uint32_t tag = records[2 * k], v = records[2 * k + 1];
      std::size_t i = tag & (capacity - 1);
      while (table_vertex[i] != empty && !(table_tag[i] == tag && same_cell(table_vertex[i], v)))
        i = (i + 1) & (capacity - 1);
      if (table_vertex[i] == empty) {
        table_vertex[i] = v;
        table_tag[i] = tag;
      }
      weld[v] = table_vertex[i];
    }
  }
}

// Weld: every vertex's cell is hashed and the vertices partitioned by hash, so the first vertex
// of a cell is the one every later vertex of that cell welds to. `scratch` (2 words a vertex)
// holds the records.
void weld_vertices(const Mesh& mesh, double relative_tolerance, std::vector<std::uint32_t>& scratch,
                   std::vector<std::uint32_t>& weld) {
  const double cell = weld_cell_size(mesh, relative_tolerance);
  RoundToNearest rounding;
  const Parts parts = partition_by_cell(mesh, cell, scratch);
  weld_parts(mesh, cell, parts, scratch, weld);
}

// Components over faces, on each welded position's first vertex. A vertex belongs to a shell
// only if a face uses it (the input vertex itself, not merely its welded twin), as in the
// referee; shell_of marks the used ones with -2 until they are numbered.
void unite_faces(const Mesh& mesh, Shells& out, UnionFind& sets) {
  const std::size_t n = mesh.vertex_count();
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    if (b == e) continue;
    for (std::uint32_t k = b; k < e; ++k) {
      const std::uint32_t v = mesh.face_vertices[k];
      if (v >= n)
        throw Error(mesh.file, "face " + std::to_string(f), "uses a vertex that does not exist");
      out.shell_of[v] = -2;
      if (k > b) sets.unite(out.weld[mesh.face_vertices[b]], out.weld[v]);
    }
  }
}

// Numbers the shells by their lowest input vertex and lists their members, ascending within a
// shell. `label` (one word a vertex) is scratch, by union-find root.
void number_shells(Shells& out, UnionFind& sets, std::uint32_t* label) {
  const std::size_t n = out.shell_of.size();
  const std::uint32_t empty = std::numeric_limits<std::uint32_t>::max();
  std::fill(label, label + n, empty);
  std::uint32_t shells = 0;
  std::vector<std::uint32_t> count;
  for (std::size_t v = 0; v < n; ++v) {
    if (out.shell_of[v] != -2) continue;
    const std::uint32_t root = sets.find(out.weld[v]);
    if (label[root] == empty) {
      label[root] = shells++;
      count.push_back(0);
    }
    out.shell_of[v] = static_cast<std::int32_t>(label[root]);
    ++count[label[root]];
  }
  out.start.assign(shells + 1, 0);
  for (std::size_t s = 0; s < count.size(); ++s) out.start[s + 1] = out.start[s] + count[s];
}

void list_members(Shells& out) {
  reserve_big(out.members, out.start.back());
  out.members.resize(out.start.back());
  std::vector<std::uint32_t> fill(out.start.begin(), out.start.end() - 1);
  for (std::size_t v = 0; v < out.shell_of.size(); ++v)
    if (out.shell_of[v] >= 0) out.members[fill[out.shell_of[v]]++] = static_cast<std::uint32_t>(v);
}

// Per welded position's first vertex: its place in the sorted order of the distinct cells; other
// vertices keep `none`.
std::vector<std::uint32_t> cell_ranks(const Mesh& mesh, const Shells& shells,
                                      double relative_tolerance) {
  const std::size_t n = mesh.vertex_count();
  const double cell = weld_cell_size(mesh, relative_tolerance);
  std::vector<std::pair<Cell, std::uint32_t>> cells;
  {
    RoundToNearest rounding;
    for (std::size_t v = 0; v < n; ++v)
      if (shells.weld[v] == v) cells.push_back({weld_cell(mesh, cell, v), std::uint32_t(v)});
  }
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first.x, a.first.y, a.first.z, a.first.object) <
           std::tie(b.first.x, b.first.y, b.first.z, b.first.object);
  });
  std::vector<std::uint32_t> rank(n, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t r = 0; r < cells.size(); ++r) rank[cells[r].second] = std::uint32_t(r);
  return rank;
}

}  // namespace

std::vector<std::uint32_t> referee_shell_order(const Mesh& mesh, const Shells& shells,
                                               double relative_tolerance) {
  if (shells.count() == 0) return {};
  const std::vector<std::uint32_t> rank = cell_ranks(mesh, shells, relative_tolerance);
  std::vector<std::uint32_t> parent(mesh.vertex_count());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = std::uint32_t(i);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto rank_of = [&](std::uint32_t v) { return rank[shells.weld[v]]; };
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    if (b == e) continue;
    const std::uint32_t root = find(rank_of(mesh.face_vertices[b]));
    for (std::uint32_t k = b + 1; k < e; ++k) parent[find(rank_of(mesh.face_vertices[k]))] = root;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> by_root;  // (root, shell)
  for (std::size_t s = 0; s < shells.count(); ++s)
    by_root.push_back({find(rank_of(shells.members[shells.start[s]])), std::uint32_t(s)});
  std::sort(by_root.begin(), by_root.end());
  std::vector<std::uint32_t> order;
  for (const auto& [root, s] : by_root) order.push_back(s);
  return order;
}

Shells find_shells(const Mesh& mesh, double relative_tolerance) {
  const std::size_t n = mesh.vertex_count();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw Error(mesh.file, "", "too many vertices");
  if (!mesh.object.empty() && mesh.object.size() != n)
    throw Error(mesh.file, "", "the object list does not have one entry per vertex");
  Shells out;
  reserve_big(out.shell_of, n);  // huge pages: a fresh page costs a fault (skinning/big_arrays.h)
  reserve_big(out.weld, n);
  out.shell_of.assign(n, -1);
  out.weld.resize(n);
  out.start.assign(1, 0);
  if (n == 0) return out;
  // One scratch buffer of two words a vertex: the weld's records, then the union-find and the
  // shell labels.
  std::vector<std::uint32_t> scratch;
  reserve_big(scratch, 2 * n);
  scratch.resize(2 * n);
  weld_vertices(mesh, relative_tolerance, scratch, out.weld);
  UnionFind sets(scratch.data(), n);
  unite_faces(mesh, out, sets);
  number_shells(out, sets, scratch.data() + n);
  scratch = {};
  list_members(out);
  return out;
}

}  // namespace autorig

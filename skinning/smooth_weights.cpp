// Bone heat on the welded surface (smooth_weights.h).
#include "skinning/smooth_weights.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "skinning/bone_model.h"
#include "skinning/parallel.h"
#include "skinning/spatial_grid.h"
#include "skinning/surface_samples.h"
#include "skinning/triangle_distance.h"

namespace autorig {
namespace {

using bone_fit::Segment;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

// Bones this close to the nearest (relatively) share its heat: a point on the plane between two
// bones (the far side of a ball joint) is warmed by both, so neither takes it alone.
constexpr double kTie = 1e-3;
// The heat's strength c in H = c / d^2. Baran and Popovic use 1; the artists' weights of the
// organic corpus are sharper, and leave-one-model-out over its 8 models picks 4 from {0.25 .. 16}
// for every fold (docs/smooth-skinning.md). AUTORIG_HEAT_C overrides it for such studies.
double heat_scale() {
  static const double c = [] {
    const char* s = std::getenv("AUTORIG_HEAT_C");
    const double v = s ? std::atof(s) : 0.0;
    return v > 0 ? v : 4.0;
  }();
  return c;
}

// A vertex on a bone is no nearer than this (x model size): H stays finite.
constexpr double kNearest = 1e-6;

// A child this close to the aim axis (cos) continues the joint's own bone.
constexpr double kAlongAim = 0.9;

// A joint this close to the end of a bone (x the bone's length) sits on it.
constexpr double kSitsOnEnd = 0.05;

// A leaf's bone runs down its axis as far as its parent's, but ends at another deforming joint
// that lies ahead on that axis (within a narrow cone): a foot or IK root that the rig keeps apart
// from the leg chain (Blender's quadrupeds, the Quaternius mechs) begins where the shin ends.
double leaf_length(const Skeleton& sk, int j, const Vec3& aim, double length) {
  constexpr double kCone = 0.25;  // the cone's radius at distance t is kCone * t
  std::vector<char> ancestor(sk.size(), 0);
  for (int a = sk[j].parent; a >= 0; a = sk[a].parent) ancestor[a] = 1;
  for (std::size_t k = 0; k < sk.size(); ++k) {
    if (static_cast<int>(k) == j || ancestor[k] || !sk[k].deform) continue;
    const Vec3 d = sk[k].position - sk[j].position;
    const double t = d.dot(aim);
    if (t <= 0 || t >= length) continue;
    if ((d - t * aim).norm() <= kCone * t) length = t;
  }
  return length;
}

// Where an axis from a point leaves the skin around it: the mesh's triangles (faces as fans) in a
// TriangleTree, built when a hub or leaf first asks.
class SkinExits {
 public:
  SkinExits(const Mesh& mesh, double model_size) : reach_(2 * model_size) {
    positions_.reserve(mesh.vertex_count());
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
      positions_.push_back(rigid_detail::position(mesh, v));
    for (std::size_t f = 0; f + 1 < mesh.face_start.size(); ++f) {
      const std::uint32_t* fv = mesh.face_vertices.data() + mesh.face_start[f];
      const std::uint32_t n = mesh.face_start[f + 1] - mesh.face_start[f];
      for (std::uint32_t c = 1; c + 1 < n; ++c) triangles_.push_back({fv[0], fv[c], fv[c + 1]});
    }
    walls_ = std::make_unique<TriangleTree>(positions_, triangles_);
  }

  // Whether `p` is inside the skin: of seven rays from it, at least four cross the mesh an odd
  // number of times (a ray may leave through a hole). The rays point in directions of no symmetry
  // (a golden-angle spiral), so that a joint on a model's plane of symmetry, where the mesh has a
  // line of edges, does not send them along it.
  bool inside(const Vec3& p) const {
    constexpr int kRays = 7;
    int odd = 0;
    for (int k = 0; k < kRays; ++k) {
      const double z = 1 - (2 * k + 1) / static_cast<double>(kRays);
      const double angle = 2.399963229728653 * (k + 0.5);  // the golden angle, radians
      const double r = std::sqrt(1 - z * z);
      const Vec3 dir(r * std::cos(angle), r * std::sin(angle), z);
      std::size_t crossings = 0;
      walls_->first_crossing(p, p + reach_ * dir, 0.0, &crossings);
      odd += static_cast<int>(crossings % 2);
    }
    return 2 * odd > kRays;
  }

  // The distance from `from` along the unit `aim` to the first surface, where `from` is inside;
  // 0 where it is not.
  double along(const Vec3& from, const Vec3& aim) const {
    if (!inside(from)) return 0.0;
    const double t = walls_->first_crossing(from, from + reach_ * aim, 0.0);
    return t < 1 ? t * reach_ : 0.0;
  }

 private:
  double reach_;  // past the far side of the model from anywhere in it
  std::vector<Vec3> positions_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::unique_ptr<TriangleTree> walls_;
};

// The bones that take weight, one or more segments per deforming joint. Where the rig's joints aim
// down a local axis (bone_fit's aim axis: Blender's bones point down +Y), a joint's bone is that
// axis: to each child along it, or where none lies along it (a hub whose children all branch off,
// a leaf) a segment down the axis as long as its mean child; such a hub outside the skin gets no
// bone, nor does a root outside it (a placement control on the ground). A leaf's runs as far as its
// parent's bone, or to where its axis leaves the skin around it where that is farther (a head to
// the top of the skull, a jaw to the chin, a shin to the hoof: the distance back to the parent says
// little of them), cut at a deforming joint ahead (leaf_length). That is the bone the artist drew,
// and where the authoring tool's own bone heat would put its weight: a frog's body hub that points
// up out of the body gets none of the belly. Without an aim axis: bone_fit's segments. Where no
// joint has a bone, each deforming joint is a point.
std::vector<Segment> weight_bones(const RigidInput& input, double model_size) {
  const Skeleton& sk = input.skeleton;
  const rigid_detail::Neighbours chain(sk, input.chains);
  const bone_fit::BoneModel model = bone_fit::build_bone_model(sk, chain, model_size);
  std::optional<SkinExits> exits;
  std::vector<Segment> out;
  auto add = [&](int j, const Vec3& b) {
    const Vec3 a = sk[j].position;
    out.push_back({j, a, b, b - a, (b - a).squaredNorm()});
  };
  const double eps = 1e-9 * model_size;
  auto places_rig = [&](int j) { return sk[j].parent < 0 && chain.children(j).size() >= 2; };
  std::vector<int> deferred;  // leaves under a root that places the rig
  for (int j = 0; j < static_cast<int>(sk.size()); ++j) {
    // Not a deforming joint, or a leaf that only marks where a bone ends: a template chain's end
    // marker, or a leaf at the place of a joint that carries on.
    if (!sk[j].deform || sk[j].chain_end_marker) continue;
    if (chain.children(j).empty() && bone_fit::carried_on_elsewhere(sk, chain, j, model_size))
      continue;
    if (model.aim < 0) {
      for (std::size_t g : model.segments_of[j]) out.push_back(model.segments[g]);
      continue;
    }
    // A root that branches places the rig (a centre of gravity on the ground, a body hub): its
    // children's bones cover the body around it, and artists leave it without weight.
    if (places_rig(j)) continue;
    const Vec3 aim = bone_fit::aim_direction(sk, j, model.aim);
    double length = 0;
    int counted = 0;
    bool along = false;
    for (int c : chain.children(j)) {
      if (!sk[c].deform) continue;
      const Vec3 d = sk[c].position - sk[j].position;
      const double len = d.norm();
      if (len <= eps) continue;
      length += len;
      ++counted;
      if (d.dot(aim) >= kAlongAim * len) {
        add(j, sk[c].position);
        along = true;
      }
    }
    if (along) continue;
    if (counted > 0) {
      length /= counted;
      // A hub outside the skin is a handle (the `Body` control above a Quaternius animal): its
      // bone would lie in the air over the skin, and the artists leave it without weight.
      if (!exits) exits.emplace(input.mesh, model_size);
      if (!exits->inside(sk[j].position)) continue;
    } else if (sk[j].parent >= 0) {
      if (places_rig(sk[j].parent)) {
        deferred.push_back(j);
        continue;
      }
      if (!exits) exits.emplace(input.mesh, model_size);
      const double to_parent = (sk[j].position - sk[sk[j].parent].position).norm();
      length = leaf_length(sk, j, aim, std::max(to_parent, exits->along(sk[j].position, aim)));
    }
    // A joint with no length to go by (a root on its own: the detached feet of the Quaternius
    // mechs) is a point.
    add(j, sk[j].position + (length > eps ? length : 0.0) * aim);
  }
  // A leaf under a root that places the rig (an IK foot parented to the ground) has no parent
  // bone to go by: the distance back to the root is the height of the rig's centre. Where it sits
  // at the end of another bone (the tip of the leg it ends), it carries that bone's length on, as
  // a leaf carries its parent's; elsewhere it runs to where its axis leaves the skin.
  const std::size_t placed = out.size();
  for (int j : deferred) {
    const Vec3 aim = bone_fit::aim_direction(sk, j, model.aim);
    if (!exits) exits.emplace(input.mesh, model_size);
    double length = exits->along(sk[j].position, aim);
    for (std::size_t g = 0; g < placed; ++g) {
      const double l = std::sqrt(out[g].l2);
      if ((out[g].b - sk[j].position).norm() <= kSitsOnEnd * l) length = std::max(length, l);
    }
    length = leaf_length(sk, j, aim, length);
    add(j, sk[j].position + (length > eps ? length : 0.0) * aim);
  }
  // A root outside the skin, its bone outside too, is a placement control on the ground under
  // the character (the `Root` of a walking man, a mannequin's root between its feet, a mech's
  // detached foot): its bone runs through the air between the legs, and the artists leave it
  // without weight. (A root at the open end of its skin, its bone running into it, keeps it.)
  std::erase_if(out, [&](const Segment& bone) {
    if (sk[bone.owner].parent >= 0) return false;
    if (!exits) exits.emplace(input.mesh, model_size);
    return !exits->inside(bone.a) && !exits->inside(bone.a + 0.5 * bone.ab);
  });
  if (!out.empty()) return out;
  for (std::size_t j = 0; j < sk.size(); ++j)
    if (sk[j].deform)
      out.push_back({static_cast<int>(j), sk[j].position, sk[j].position, Vec3::Zero(), 0});
  return out;
}

// One shell's welded surface: its distinct welded vertices (input indices of the weld's
// representatives, ascending) and its triangles over them (faces as fans from their first vertex).
struct Surface {
  std::vector<std::uint32_t> vertices;                  // input indices (welded representatives)
  std::vector<Vec3> positions;                          // per local vertex
  std::vector<std::array<std::uint32_t, 3>> triangles;  // local indices

  // The local index of input vertex v of this shell.
  std::uint32_t local(const Shells& shells, std::uint32_t v) const {
    return static_cast<std::uint32_t>(
        std::lower_bound(vertices.begin(), vertices.end(), shells.weld[v]) - vertices.begin());
  }
};

Surface welded_surface(const Mesh& mesh, const Shells& shells, const bone_fit::ShellFaces& faces,
                       std::size_t s) {
  Surface out;
  for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k)
    out.vertices.push_back(shells.weld[shells.members[k]]);
  std::sort(out.vertices.begin(), out.vertices.end());
  out.vertices.erase(std::unique(out.vertices.begin(), out.vertices.end()), out.vertices.end());
  for (std::uint32_t v : out.vertices) out.positions.push_back(rigid_detail::position(mesh, v));
  for (std::uint32_t k = faces.start[s]; k < faces.start[s + 1]; ++k) {
    const std::uint32_t f = faces.faces[k];
    const std::uint32_t* v = mesh.face_vertices.data() + mesh.face_start[f];
    const std::uint32_t n = mesh.face_start[f + 1] - mesh.face_start[f];
    for (std::uint32_t c = 1; c + 1 < n; ++c) {
      const std::array<std::uint32_t, 3> t{out.local(shells, v[0]), out.local(shells, v[c]),
                                           out.local(shells, v[c + 1])};
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) out.triangles.push_back(t);
    }
  }
  return out;
}

// The cotangent stiffness (clamped at 0) as its lower triangle, off the diagonal (the solvers read
// the lower triangle only), its diagonal, and the lumped area of each vertex.
void stiffness_and_area(const Surface& surface, std::vector<Triplet>& lower,
                        std::vector<double>& diagonal, std::vector<double>& area) {
  const std::size_t n = surface.positions.size();
  area.assign(n, 0.0);
  diagonal.assign(n, 0.0);
  lower.reserve(3 * surface.triangles.size() + n);
  auto at = [&](std::uint32_t i) -> const Vec3& { return surface.positions[i]; };
  for (const auto& t : surface.triangles) {
    const Vec3 p[3] = {at(t[0]), at(t[1]), at(t[2])};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0)) continue;
    for (int c = 0; c < 3; ++c) area[t[c]] += twice_area / 6;
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c faces the edge (c+1, c+2).
      const int i = (c + 1) % 3, j = (c + 2) % 3;
      const double cot = (p[i] - p[c]).dot(p[j] - p[c]) / twice_area;
      const double w = 0.5 * std::max(cot, 0.0);
      if (w == 0) continue;
      lower.emplace_back(std::max(t[i], t[j]), std::min(t[i], t[j]), -w);
      diagonal[t[i]] += w;
      diagonal[t[j]] += w;
    }
  }
  // A vertex of no area (on degenerate triangles only) still needs a mass: the mean one.
  double total = 0;
  for (double x : area) total += x;
  const double fallback = total > 0 ? total / static_cast<double>(n) : 1.0;
  for (double& x : area)
    if (!(x > 0)) x = fallback;
}

// Per vertex: the bones it takes heat from (the nearest it sees and those as near, within kTie; or,
// seeing none, the nearest and those within kUnseenShare of it) and its heat H = c / d^2.
struct Heat {
  std::vector<double> h;                  // per vertex
  std::vector<std::vector<int>> nearest;  // per vertex: owners of the nearest bones
};

// The point of `bone` nearest p.
Vec3 nearest_on(const Segment& bone, const Vec3& p) {
  const double t = bone.l2 > 0 ? std::clamp((p - bone.a).dot(bone.ab) / bone.l2, 0.0, 1.0) : 0.0;
  return bone.a + t * bone.ab;
}

// A vertex's own triangles meet the segment from it at parameter 0; a crossing this close to the
// vertex (a share of the segment) is one of them, not a wall between it and the bone.
constexpr double kOwnTriangles = 1e-3;

// A vertex takes heat from a bone it sees only when that bone is no more than this many times as
// far as its nearest: a bone much farther off that shows through a gap or a mouth is not the
// skin's own. Chosen from 1.5, 2, 3 and no limit by leave-one-model-out over the 33 shared files
// (docs/smooth-skinning.md): 32 of 33 folds pick 3; measured again with session 12's rules, 30 of
// 33.
constexpr double kVisibleWithin = 3;

// A vertex that sees none of those bones shares its heat among every bone no farther than this
// (relatively) beyond its nearest. Without a line of sight, distance alone says little between
// bones at about the same distance: the snake's upper snout is as near its tongue's bones, behind
// the palate, as the mouth's own, and the frog's shins lie as near the root-level feet as their
// own bone. Chosen from 0.1 to 1 by leave-one-model-out over the 33 shared files
// (docs/smooth-skinning.md): every fold picks 0.25. Measured again with session 12's rules, 0.25
// and 0.5 tie to within 3e-6 of the files' mean, and the frog's own fold picks 0.25.
constexpr double kUnseenShare = 0.25;

// Skin behind the start of a bone that branches off the middle of another part (a thigh off the
// hips, an arm off the chest, an ear off the head) is counted this many times as far from it. Where
// a bone begins at the end of another (a chain), the skin around the joint lies between the two
// and is shared; where it branches off, the part's own bone lies deep inside the part, and by
// distance alone the part's skin around the branch would go to the branch. Chosen from 1 to 3 by
// leave-one-model-out over the 33 shared files (docs/smooth-skinning.md): every fold picks 1.5.
constexpr double kBehindBranch = 1.5;

// Per bone: whether it branches off, beginning at no other bone's end (within kSitsOnEnd of that
// bone's length). A point (a joint without a bone) does not.
std::vector<char> branching(const std::vector<Segment>& bones) {
  std::vector<char> out(bones.size(), 0);
  for (std::size_t b = 0; b < bones.size(); ++b) {
    if (bones[b].l2 <= 0) continue;
    out[b] = 1;
    for (std::size_t q = 0; q < bones.size() && out[b]; ++q)
      if (q != b && (bones[q].b - bones[b].a).norm() <= kSitsOnEnd * std::sqrt(bones[q].l2))
        out[b] = 0;
  }
  return out;
}

// The distance from p to `bone`, counted kBehindBranch times where the bone branches off and p
// lies behind its start.
double heat_distance(const Vec3& p, const Segment& bone, bool branches) {
  const double d = bone_fit::segment_distance(p, bone);
  return branches && (p - bone.a).dot(bone.ab) <= 0 ? kBehindBranch * d : d;
}

Heat nearest_bones(const Surface& surface, const std::vector<Segment>& bones, double model_size) {
  Heat out;
  const std::size_t n = surface.positions.size();
  out.h.resize(n);
  out.nearest.resize(n);
  const TriangleTree walls(surface.positions, surface.triangles);
  const std::vector<char> branches = branching(bones);
  parallel_ranges(n, [&](std::size_t begin, std::size_t end) {
    std::vector<double> d(bones.size());
    std::vector<std::pair<double, std::size_t>> by_distance;  // distance, bone
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3& p = surface.positions[i];
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t b = 0; b < bones.size(); ++b) {
        d[b] = heat_distance(p, bones[b], branches[b]);
        nearest = std::min(nearest, d[b]);
      }
      // Only the bones that the two loops below may reach, nearest first.
      const double reach =
          std::max(kVisibleWithin * nearest, kNearest * model_size) * (1 + kUnseenShare);
      by_distance.clear();
      for (std::size_t b = 0; b < bones.size(); ++b)
        if (d[b] <= reach) by_distance.push_back({d[b], b});
      std::sort(by_distance.begin(), by_distance.end());
      // The nearest bone the vertex sees (Baran and Popovic's visibility: the segment to it
      // crosses no surface) among those within kVisibleWithin of the nearest, with the seen
      // bones as near as it; where it sees none of them, the nearest and every bone within
      // kUnseenShare of it.
      std::size_t pick = 0;
      bool seen = false;
      for (std::size_t k = 0;
           k < by_distance.size() && by_distance[k].first <= kVisibleWithin * by_distance[0].first;
           ++k)
        if (!walls.blocked(p, nearest_on(bones[by_distance[k].second], p), kOwnTriangles)) {
          pick = k;
          seen = true;
          break;
        }
      const double best = std::max(by_distance[pick].first, kNearest * model_size);
      const double within = best * (1 + (seen ? kTie : kUnseenShare));
      out.h[i] = heat_scale() / (best * best);
      for (std::size_t k = pick; k < by_distance.size(); ++k) {
        if (by_distance[k].first > within) break;
        const Segment& bone = bones[by_distance[k].second];
        if (seen && k > pick && walls.blocked(p, nearest_on(bone, p), kOwnTriangles)) continue;
        if (std::find(out.nearest[i].begin(), out.nearest[i].end(), bone.owner) ==
            out.nearest[i].end())
          out.nearest[i].push_back(bone.owner);
      }
    }
  });
  return out;
}

// The strongest few influences of one vertex, kept as the joints' solutions come in.
struct Strongest {
  std::array<Influence, 4> best{{{-1, 0}, {-1, 0}, {-1, 0}, {-1, 0}}};
  std::array<double, 4> weight{};

  void add(int joint, double w) {
    if (!(w > weight.back())) return;
    std::size_t k = best.size() - 1;
    // Ties go to the lower joint index, which comes first (joints arrive in ascending order).
    for (; k > 0 && w > weight[k - 1]; --k) {
      weight[k] = weight[k - 1];
      best[k] = best[k - 1];
    }
    weight[k] = w;
    best[k] = {joint, 0};
  }

  // The first `max_influences`, those under `min_weight` dropped (the strongest always kept),
  // renormalised.
  SmoothInfluences normalised(const SmoothOptions& options) const {
    SmoothInfluences out;
    out.fill({-1, 0.0f});
    const std::size_t keep = std::min(options.max_influences, best.size());
    double sum = 0;
    std::size_t k = 0;
    for (; k < keep && best[k].joint >= 0; ++k) {
      if (k > 0 && weight[k] < options.min_weight) break;
      sum += weight[k];
    }
    for (std::size_t q = 0; q < k; ++q)
      out[q] = {best[q].joint, static_cast<float>(weight[q] / sum)};
    return out;
  }
};

// A factorised system: CHOLMOD's supernodal Cholesky for a large surface, Eigen's simplicial one
// for a small piece (where CHOLMOD's setup costs more than the factorisation).
constexpr std::size_t kSupernodalFrom = 20000;  // welded vertices
constexpr std::size_t kBlock = 4;               // right-hand sides solved together

class Factorised {
 public:
  virtual ~Factorised() = default;
  // False when the factorisation failed.
  virtual bool solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& out) const = 0;
};

template <class Solver>
class FactorisedWith : public Factorised {
 public:
  explicit FactorisedWith(const SparseMatrix& a) { solver_.compute(a); }
  bool solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& out) const override {
    if (solver_.info() != Eigen::Success) return false;
    out = solver_.solve(rhs);
    return true;
  }

 private:
  Solver solver_;
};

std::unique_ptr<Factorised> factorise(const SparseMatrix& a) {
  if (static_cast<std::size_t>(a.rows()) >= kSupernodalFrom)
    return std::make_unique<FactorisedWith<Eigen::CholmodSupernodalLLT<SparseMatrix>>>(a);
  return std::make_unique<FactorisedWith<Eigen::SimplicialLDLT<SparseMatrix>>>(a);
}

// The surface with its vertices merged cell by cell on a grid whose cells each hold about
// 1 / `target` of its area, triangles mapped to the cells' vertices (those left with fewer than
// three cells dropped, repeats kept once). `cell_of` gets each vertex's coarse vertex.
Surface coarsened(const Surface& fine, std::size_t target, std::vector<std::uint32_t>& cell_of) {
  double area = 0;
  Vec3 lo = fine.positions.front(), hi = lo;
  for (const Vec3& p : fine.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const auto& t : fine.triangles)
    area += 0.5 * (fine.positions[t[1]] - fine.positions[t[0]])
                      .cross(fine.positions[t[2]] - fine.positions[t[0]])
                      .norm();
  const double cell = std::max(std::sqrt(area / static_cast<double>(target)),
                               1e-9 * std::max((hi - lo).norm(), 1e-300));
  std::unordered_map<std::uint64_t, std::uint32_t> cells;
  Surface out;
  std::vector<double> count;
  cell_of.resize(fine.positions.size());
  for (std::size_t i = 0; i < fine.positions.size(); ++i) {
    const Vec3 q = ((fine.positions[i] - lo) / cell).array().floor();
    const std::uint64_t key = (static_cast<std::uint64_t>(q.x()) << 42) ^
                              (static_cast<std::uint64_t>(q.y()) << 21) ^
                              static_cast<std::uint64_t>(q.z());
    const auto [it, added] =
        cells.try_emplace(key, static_cast<std::uint32_t>(out.positions.size()));
    if (added) {
      out.positions.push_back(Vec3::Zero());
      count.push_back(0);
    }
    cell_of[i] = it->second;
    out.positions[it->second] += fine.positions[i];
    count[it->second] += 1;
  }
  for (std::size_t c = 0; c < out.positions.size(); ++c) out.positions[c] /= count[c];
  for (const auto& t : fine.triangles) {
    std::array<std::uint32_t, 3> m{cell_of[t[0]], cell_of[t[1]], cell_of[t[2]]};
    if (m[0] == m[1] || m[1] == m[2] || m[0] == m[2]) continue;
    std::rotate(m.begin(), std::min_element(m.begin(), m.end()), m.end());
    out.triangles.push_back(m);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  out.triangles.erase(std::unique(out.triangles.begin(), out.triangles.end()), out.triangles.end());
  return out;
}

// The weights of every vertex of `surface`.
std::vector<SmoothInfluences> solve_surface(const Surface& surface,
                                            const std::vector<Segment>& bones, double model_size,
                                            const SmoothOptions& options) {
  const std::size_t n = surface.positions.size();
  std::vector<Triplet> entries;
  std::vector<double> diagonal, area;
  stiffness_and_area(surface, entries, diagonal, area);
  const Heat heat = nearest_bones(surface, bones, model_size);
  Eigen::VectorXd mass_heat(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    mass_heat[static_cast<Eigen::Index>(i)] = area[i] * heat.h[i];
    entries.emplace_back(static_cast<int>(i), static_cast<int>(i),
                         diagonal[i] + area[i] * heat.h[i]);
  }
  SparseMatrix a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(entries.begin(), entries.end());
  std::vector<int> joints;
  for (const auto& near : heat.nearest) joints.insert(joints.end(), near.begin(), near.end());
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  // Joint by joint, block by block: the right-hand side is the heat each vertex takes from that
  // joint's bone (its nearest, shared among equally near ones), times its area.
  std::vector<Strongest> top(n);
  Eigen::MatrixXd rhs, w;
  const auto solver = factorise(a);
  for (std::size_t first = 0; first < joints.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, joints.size() - first);
    rhs.setZero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(count));
    for (std::size_t i = 0; i < n; ++i) {
      const auto& near = heat.nearest[i];
      for (int j : near) {
        const auto at =
            std::lower_bound(joints.begin() + static_cast<std::ptrdiff_t>(first),
                             joints.begin() + static_cast<std::ptrdiff_t>(first + count), j);
        if (at == joints.begin() + static_cast<std::ptrdiff_t>(first + count) || *at != j) continue;
        rhs(static_cast<Eigen::Index>(i),
            at - joints.begin() - static_cast<std::ptrdiff_t>(first)) =
            mass_heat[static_cast<Eigen::Index>(i)] / static_cast<double>(near.size());
      }
    }
    // Where the factorisation fails (it cannot on a positive definite system, but a mesh of
    // nothing but degenerate triangles is met in the wild), each vertex keeps its nearest bones.
    if (!solver->solve(rhs, w)) w = rhs.array().colwise() / mass_heat.array();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < count; ++c)
        top[i].add(joints[first + c],
                   w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)));
  }
  std::vector<SmoothInfluences> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = top[i].normalised(options);
  return out;
}

// A surface of more welded vertices than this is solved on a coarser one (coarsened), each vertex
// taking its cell's weights: bone heat varies over the length of a bone, far more slowly than
// from vertex to vertex, and the factorisation's cost grows faster than the surface.
constexpr std::size_t kFinestSolved = 200000;

// One shell's influences, one entry per member (Shells::members order; every member of a welded
// vertex the same).
std::vector<SmoothInfluences> solve_shell(const RigidInput& input,
                                          const bone_fit::ShellFaces& faces,
                                          const std::vector<Segment>& bones, double model_size,
                                          std::size_t s, const SmoothOptions& options) {
  const Surface surface = welded_surface(input.mesh, input.shells, faces, s);
  const std::size_t n = surface.positions.size();
  std::vector<SmoothInfluences> by_local;
  if (n > kFinestSolved) {
    std::vector<std::uint32_t> cell_of;
    const std::vector<SmoothInfluences> by_cell =
        solve_surface(coarsened(surface, kFinestSolved / 2, cell_of), bones, model_size, options);
    by_local.resize(n);
    for (std::size_t i = 0; i < n; ++i) by_local[i] = by_cell[cell_of[i]];
  } else {
    by_local = solve_surface(surface, bones, model_size, options);
  }
  std::vector<SmoothInfluences> out;
  out.reserve(input.shells.size(s));
  for (std::uint32_t k = input.shells.start[s]; k < input.shells.start[s + 1]; ++k)
    out.push_back(by_local[surface.local(input.shells, input.shells.members[k])]);
  return out;
}

// What every shell's solve shares: the bones and the shells' faces, made once a run (when a first
// shell is solved), so that every shell blends over the same bones.
class HeatSetup {
 public:
  explicit HeatSetup(const RigidInput& input) : input_(input) {}

  // Per shell of `which`, its members' influences; all empty when no deforming joint has a bone.
  std::vector<std::vector<SmoothInfluences>> solve(const std::vector<std::uint32_t>& which,
                                                   const SmoothOptions& options) {
    std::vector<std::vector<SmoothInfluences>> out(which.size());
    if (which.empty()) return out;
    if (!made_) {
      model_size_ = bone_fit::model_size(input_.mesh);
      bones_ = weight_bones(input_, model_size_);
      faces_ = bone_fit::group_faces(input_.mesh, input_.shells);
      made_ = true;
    }
    if (bones_.empty()) return out;
    parallel_ranges(which.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k)
        out[k] = solve_shell(input_, faces_, bones_, model_size_, which[k], options);
    });
    return out;
  }

 private:
  const RigidInput& input_;
  bool made_ = false;
  double model_size_ = 0;
  std::vector<Segment> bones_;
  bone_fit::ShellFaces faces_;
};

constexpr SmoothInfluences kNoInfluences{{{-1, 0.0f}, {-1, 0.0f}, {-1, 0.0f}, {-1, 0.0f}}};

}  // namespace

const SmoothInfluences& VertexInfluences::operator[](std::size_t v) const {
  return slot_[v] >= 0 ? pool_[static_cast<std::size_t>(slot_[v])] : kNoInfluences;
}

void VertexInfluences::set(std::size_t v, const SmoothInfluences& influences) {
  slot_[v] = static_cast<std::int32_t>(pool_.size());
  pool_.push_back(influences);
}

std::vector<SmoothInfluences> smooth_weights(const RigidInput& input,
                                             const std::vector<std::uint32_t>& which,
                                             const SmoothOptions& options) {
  std::vector<SmoothInfluences> out(input.mesh.vertex_count(), kNoInfluences);
  const std::vector<std::vector<SmoothInfluences>> by_shell =
      HeatSetup(input).solve(which, options);
  for (std::size_t k = 0; k < which.size(); ++k)
    for (std::size_t m = 0; m < by_shell[k].size(); ++m)
      out[input.shells.members[input.shells.start[which[k]] + m]] = by_shell[k][m];
  return out;
}

namespace {

// The share of a shell's weight (its members' influences) on its strongest joint, the referee's
// rigidity; `joint` gets that joint, -1 when the shell has no influence.
double strongest_share(const std::vector<SmoothInfluences>& members, int& joint) {
  std::vector<std::pair<int, double>> sums;
  double total = 0;
  for (const SmoothInfluences& influences : members)
    for (const Influence& i : influences) {
      if (i.joint < 0) continue;
      auto it =
          std::find_if(sums.begin(), sums.end(), [&](const auto& x) { return x.first == i.joint; });
      if (it == sums.end())
        sums.push_back({i.joint, i.weight});
      else
        it->second += i.weight;
      total += i.weight;
    }
  joint = -1;
  double best = 0;
  for (const auto& [j, w] : sums)
    if (w > best) {
      best = w;
      joint = j;
    }
  return total > 0 ? best / total : 1.0;
}

// Before any solve, under `automatic`: a shell the rigid strategy is sure one joint moves (its
// probability that none does under kBlendedFrom) stays rigid.
bool may_bend(const ShellAssignment& a) {
  return a.blended < 0 || a.blended >= kBlendedFrom;
}

// After the solve, for a shell may_bend let through: where the strategy gave its doubt, that
// decided; where it gives none, bone heat puts under half of the shell on one joint, with two or
// more joints inside.
bool bends(const ShellAssignment& a, double share, std::size_t joints_inside) {
  return a.blended >= 0 || (share < 0.5 && joints_inside >= 2);
}

// The deforming joints inside each shell's box.
std::vector<std::vector<int>> joints_inside(const RigidInput& input) {
  std::vector<std::vector<int>> out(input.shells.count());
  for (std::size_t s = 0; s < out.size(); ++s) {
    const Box box = bone_fit::shell_box(input.mesh, input.shells, s);
    for (std::size_t j = 0; j < input.skeleton.size(); ++j)
      if (input.skeleton[j].deform && contains(box, input.skeleton[j].position))
        out[s].push_back(static_cast<int>(j));
  }
  return out;
}

// The rigid shells of `treatments` (not forced rigid by an override) seated in smooth skin: the
// centre of the shell's box inside a smooth shell's box whose diagonal is at least kSeatedRatio
// times the shell's.
std::vector<std::uint32_t> seated_pieces(const RigidInput& input,
                                         const std::vector<ShellTreatment>& treatments,
                                         const std::vector<ForcedTreatment>& forced) {
  std::vector<Box> boxes(input.shells.count());
  std::vector<double> diagonal(boxes.size());
  std::vector<std::size_t> skin;
  for (std::size_t s = 0; s < boxes.size(); ++s) {
    boxes[s] = bone_fit::shell_box(input.mesh, input.shells, s);
    diagonal[s] = (boxes[s].hi - boxes[s].lo).norm();
    if (treatments[s].smooth) skin.push_back(s);
  }
  std::vector<std::uint32_t> out;
  if (skin.empty()) return out;
  std::vector<Box> skin_boxes;
  for (std::size_t h : skin) skin_boxes.push_back(boxes[h]);
  const BoxGrid grid(std::move(skin_boxes), 0.0);  // a mesh may have many smooth shells
  for (std::size_t s = 0; s < boxes.size(); ++s) {
    if (treatments[s].smooth || (s < forced.size() && forced[s] == ForcedTreatment::rigid))
      continue;
    const Vec3 centre = 0.5 * (boxes[s].lo + boxes[s].hi);
    for (std::size_t k : grid.meeting(Box{centre, centre}))
      if (diagonal[skin[k]] >= kSeatedRatio * diagonal[s]) {
        out.push_back(static_cast<std::uint32_t>(s));
        break;
      }
  }
  return out;
}

// Each seated piece (seated_pieces) goes whole to the joint its own bone heat puts most on.
void seat_pieces(const RigidInput& input, HeatSetup& heat,
                 const std::vector<ShellAssignment>& assignments,
                 const std::vector<ForcedTreatment>& forced, const SmoothOptions& options,
                 std::vector<ShellTreatment>& treatments) {
  const std::vector<std::uint32_t> pieces = seated_pieces(input, treatments, forced);
  const std::vector<std::vector<SmoothInfluences>> by_piece = heat.solve(pieces, options);
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::uint32_t s = pieces[k];
    if (assignments[s].overridden) continue;  // an override named its joint
    int joint = -1;
    const double share = strongest_share(by_piece[k], joint);
    const int before = assignments[s].joint;
    if (joint < 0 || joint == before) continue;  // where the two agree, nothing changes
    treatments[s] = {
        false,
        fmt::format("rigid: a piece seated in smooth skin, whole on the joint bone heat gives it "
                    "as it does the skin around it ({:.0f}% on {}; the rigid strategy chose {})",
                    100 * share, input.skeleton[joint].id,
                    before >= 0 ? input.skeleton[before].id : "no joint"),
        joint, share};
  }
}

}  // namespace

const char* skin_mode_name(SkinMode mode) {
  for (const auto& [name, m] : kSkinModeNames)
    if (m == mode) return name;
  return "auto";
}

SkinModes skin_modes(const RigidInput& input, const std::vector<ShellAssignment>& assignments,
                     SkinMode mode, const std::vector<ForcedTreatment>& forced,
                     const SmoothOptions& options) {
  const std::size_t n = input.shells.count();
  auto forced_as = [&](std::size_t s) {
    return s < forced.size() ? forced[s] : ForcedTreatment::none;
  };
  SkinModes out;
  out.treatments.resize(n);
  std::vector<std::vector<int>> inside;
  if (mode == SkinMode::automatic) inside = joints_inside(input);
  std::vector<std::uint32_t> tried;
  for (std::size_t s = 0; s < n; ++s) {
    const ForcedTreatment f = forced_as(s);
    if (f == ForcedTreatment::rigid)
      out.treatments[s] = {false, "rigid: an override says so"};
    else if (f == ForcedTreatment::smooth || mode == SkinMode::smooth ||
             (mode == SkinMode::automatic && !inside[s].empty() && may_bend(assignments[s])))
      tried.push_back(static_cast<std::uint32_t>(s));
    else if (mode == SkinMode::rigid)
      out.treatments[s] = {false, "rigid (--mode rigid)"};
    else if (inside[s].empty())
      out.treatments[s] = {false, "rigid: no joint lies inside it, so none bends it"};
    else
      out.treatments[s] = {false, "rigid: the rigid strategy is sure one joint moves it"};
  }
  HeatSetup heat(input);
  const std::vector<std::vector<SmoothInfluences>> by_shell = heat.solve(tried, options);
  std::vector<std::size_t> smooth;  // indices into tried
  for (std::size_t k = 0; k < tried.size(); ++k) {
    const std::uint32_t s = tried[k];
    int joint = -1;
    const double share = strongest_share(by_shell[k], joint);
    const std::string on = fmt::format("{:.0f}% on {}", 100 * share,
                                       joint >= 0 ? input.skeleton[joint].id : "no joint");
    ShellTreatment& t = out.treatments[s];
    if (joint < 0)  // no deforming joint has a bone to blend over
      t = {false, "rigid: no deforming joint has a bone to blend it over"};
    else if (forced_as(s) == ForcedTreatment::smooth)
      t = {true, "smooth: an override says so; " + on};
    else if (mode == SkinMode::smooth)
      t = {true, "smooth (--mode smooth); " + on};
    else if (share < kRigidShare && bends(assignments[s], share, inside[s].size()))
      t = {true,
           fmt::format("smooth: its skin bends at the {} joint{} inside it; bone heat puts {}",
                       inside[s].size(), inside[s].size() == 1 ? "" : "s", on)};
    else
      t = {false, "rigid: bone heat puts " + on};
    if (!t.smooth) continue;
    t.strongest = joint;
    t.share = share;
    smooth.push_back(k);
  }
  if (smooth.empty()) return out;
  seat_pieces(input, heat, assignments, forced, options, out.treatments);
  out.smooth = VertexInfluences(input.mesh.vertex_count());
  for (std::size_t k : smooth)
    for (std::size_t m = 0; m < by_shell[k].size(); ++m)
      out.smooth.set(input.shells.members[input.shells.start[tried[k]] + m], by_shell[k][m]);
  return out;
}

}  // namespace autorig

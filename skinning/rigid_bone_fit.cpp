// bone_fit, the default rigid strategy: a shell goes to the joint whose bone best explains its
// surface. docs/rigid-skinning.md gives the reasoning and the figures; in short:
//
// 1. Bones. Every joint owns segments: to the joints its bone reaches (its chain's next joint; at
//    a branch, the children in the joint's aim direction, or all of them when none is), and a leaf
//    (a chain end with no children) a segment of its parent bone's length along its aim direction.
//    The aim axis is the local axis of the joints' bind orientations that points at their children
//    (Blender's +Y, a template's aim axis); it is found from the skeleton itself and used only when
//    most joints agree, else the direction from the previous joint stands in.
//    Not every joint may take a shell: a template's chain end (`…_end`) marks where its chain's
//    last bone stops and adds nothing (fingers or claws often carry on past it); a leaf at the same
//    place as a joint that carries on (an IK target, a chain end on the next chain's first joint)
//    is left out; a leaf that is a side branch of its parent (an eye, a pole target) takes only
//    shells that contain it.
// 2. Fit. Surface samples (triangles split to ~1% of the model size, each sample weighted by its
//    area, so vertex density does not vote) measure their distance to every bone; the shell goes to
//    the joint with the least area-weighted mean distance. Only joints that could be among the best
//    three are measured (every bone's mean distance is within its distance from the samples'
//    centroid +- their mean distance from it), so the work is about samples x a few joints.
// 3. Hubs. A shell centred on a joint C that its bone P -> C ends at (a ball, a housing, a fork) is
//    split by the surface it has on each side. One clearly on a side goes there. Shells centred on
//    C go to the other side than a piece that is clearly on one side (mating parts of one hinge);
//    two or more centred ones are split, the one reaching furthest toward P to P, the rest to C; a
//    lone centred one is the housing at the end of P's bone and goes to P.
// 4. Fastened pieces. A fit that is a near tie between two bones (second distance within 15% of
//    the first: a jaw between the neck's bone and the head's, an ear beside the top of the head,
//    a bolt on a plate near the next bone) follows the larger piece whose box holds most of its
//    own (at least a quarter), when that piece goes to one of the two joints and is itself sure.
// 5. Nested pieces. A side joint that would move nothing (a look-at joint between the eyes) takes
//    the innermost pieces nested in a larger piece of its parent joint (an eye disc in its
//    socket) when it is nearer to them than its parent's bone. A nearer side joint passed over
//    that still moves nothing caps the shell's confidence at 0.45: it may have been meant for it.
// 6. Questions. A piece that bridges two larger pieces of different joints (its box reaching into
//    each, at places apart: a collar between body and head, a tube between two housings) and a
//    piece given to a branching root (a hips joint: whether the root carries the pelvis is the
//    rig's convention) are capped at 0.45, so flagged at the default threshold.
// Confidence: for a fit, 2*phi - 1 + (1 - d1/d2), clamped to 0..1, where phi is the share of the
//    surface nearer the winner's bone than the runner-up's (a sample equally near both counts
//    half) and d1, d2 their mean distances; hubs, fastened and nested pieces get fixed levels by
//    kind (docs/rigid-skinning.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "skinning/big_arrays.h"
#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"

namespace autorig {
namespace {

using rigid_detail::position;

constexpr double kAimTolerance = 0.99;    // cos: a child lies along the tested axis
constexpr double kMainCosAim = 0.9;       // cos: a branch child the aim axis points at
constexpr double kMainCosPrevious = 0.5;  // cos: without an aim axis, a child continuing the chain
constexpr double kMainTie = 0.05;         // children this close to the best one are reached too
constexpr double kLeafLength = 1.0;       // a leaf's segment, in lengths of its parent bone
constexpr double kCoincident = 1e-6;      // joints this close (x model size) are at one place
constexpr double kSampleSpacing = 0.01;   // x model size
constexpr int kMaxSplit = 8;              // a triangle is split into at most 8 x 8 samples
constexpr double kHubLow = 0.25;      // a hub has at least this share of its surface on each side
constexpr double kHubCentred = 0.15;  // |share - 0.5| up to this: centred on the joint
constexpr double kHubSize = 1.0;      // a hub is no longer than the two bones meeting at it
constexpr double kSideCap = 0.45;     // confidence cap when a nearer side joint was passed over
constexpr double kRootCap = 0.45;     // confidence cap for a shell given to a branching root
constexpr double kFastenTie =
    1.15;  // a fit this close to a tie (d2/d1) may follow what it is fastened to
constexpr double kFastenInside = 0.25;  // share of a piece's box inside the larger piece's box
constexpr double kFastenLarger = 1.5;   // the larger piece's box diagonal, in the piece's
constexpr double kFastenConfidence = 0.6;
constexpr double kNestedConfidence = 0.55;
constexpr double kBridgeInside = 0.1;  // share of a piece's box inside each of two larger pieces
constexpr double kBridgeCap = 0.45;
constexpr std::size_t kKeptDistances = std::size_t{1} << 22;  // per-sample distances kept (32 MB)

struct Segment {
  int owner;  // the joint whose bone it is
  Vec3 a, b, ab;
  double l2;  // |ab|^2
};

inline double segment_distance(const Vec3& p, const Segment& s) {
  if (s.l2 <= 0) return (p - s.a).norm();
  const double t = (p - s.a).dot(s.ab) / s.l2;
  // The ends exactly, so a point beyond a joint is equally far from the two bones meeting there.
  if (t <= 0) return (p - s.a).norm();
  if (t >= 1) return (p - s.b).norm();
  return (p - (s.a + t * s.ab)).norm();
}

Vec3 unit(const Vec3& v) {
  const double n = v.norm();
  return n > 1e-300 ? Vec3(v / n) : Vec3::Zero();
}

// What step 1 of the header comment describes.
struct BoneModel {
  std::vector<Segment> segments;
  std::vector<std::vector<std::size_t>> segments_of;  // per joint
  std::vector<std::vector<int>> reaches;              // per joint: the joints its bone goes to
  std::vector<char> candidate, side_leaf;
  std::vector<char>
      branching_root;  // a root with several children (a hips or centre-of-gravity joint)
  std::vector<double> bone_length;  // the longest segment a joint owns
  int aim = -1;                     // 0..5: +X, -X, +Y, -Y, +Z, -Z of the bind orientation
};

Vec3 aim_direction(const Skeleton& skeleton, int joint, int aim) {
  const Mat3 r = skeleton[joint].orientation.toRotationMatrix();
  return r.col(aim / 2) * (aim % 2 == 0 ? 1.0 : -1.0);
}

// The distance from p to joint j's bone (the nearest of its segments); infinite for a joint
// without one.
inline double bone_distance(const BoneModel& bones, std::size_t j, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t g : bones.segments_of[j])
    best = std::min(best, segment_distance(p, bones.segments[g]));
  return best;
}

BoneModel build_bones(const Skeleton& skeleton, const rigid_detail::Neighbours& chain,
                      double model_size) {
  const std::size_t n = skeleton.size();
  const double eps = 1e-9 * model_size;
  auto pos = [&](int j) -> const Vec3& { return skeleton[j].position; };
  BoneModel m;

  // The aim axis: the signed local axis that points at the children of at least half the joints.
  std::array<int, 6> votes{};
  int total = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (int c : chain.children(static_cast<int>(j))) {
      const Vec3 d = pos(c) - pos(static_cast<int>(j));
      const double len = d.norm();
      if (len <= eps) continue;
      ++total;
      for (int k = 0; k < 6; ++k)
        if (aim_direction(skeleton, static_cast<int>(j), k).dot(d / len) >= kAimTolerance)
          ++votes[k];
    }
  if (total > 0) {
    const auto best = std::max_element(votes.begin(), votes.end());
    if (2 * *best >= total) m.aim = static_cast<int>(best - votes.begin());
  }

  std::vector<int> subtree(n, 1);
  for (std::size_t j = n; j-- > 0;)
    if (skeleton[j].parent >= 0) subtree[skeleton[j].parent] += subtree[j];

  // Where each bone reaches.
  m.reaches.resize(n);
  for (std::size_t ju = 0; ju < n; ++ju) {
    const int j = static_cast<int>(ju);
    if (chain.next(j) != j) {
      m.reaches[ju] = {chain.next(j)};
      continue;
    }
    const std::vector<int>& kids = chain.children(j);
    if (kids.empty()) continue;
    Vec3 ref = Vec3::Zero();
    double threshold = 2;
    if (m.aim >= 0) {
      ref = aim_direction(skeleton, j, m.aim);
      threshold = kMainCosAim;
    } else if (chain.previous(j) != j && (pos(j) - pos(chain.previous(j))).norm() > eps) {
      ref = unit(pos(j) - pos(chain.previous(j)));
      threshold = kMainCosPrevious;
    }
    std::vector<int>& reach = m.reaches[ju];
    if (threshold <= 1) {
      double best = -2;
      for (int c : kids) best = std::max(best, unit(pos(c) - pos(j)).dot(ref));
      if (best >= threshold)
        for (int c : kids)
          if (unit(pos(c) - pos(j)).dot(ref) >= best - kMainTie) reach.push_back(c);
    }
    if (reach.empty()) {
      if (skeleton[ju].parent < 0) {
        int pick = kids.front();
        for (int c : kids)
          if (subtree[c] > subtree[pick]) pick = c;
        reach.push_back(pick);
      } else {
        reach = kids;
      }
    }
  }

  // Which joints may take a shell.
  m.candidate.assign(n, 1);
  m.side_leaf.assign(n, 0);
  m.branching_root.assign(n, 0);
  for (std::size_t ju = 0; ju < n; ++ju)
    m.branching_root[ju] =
        skeleton[ju].parent < 0 && chain.children(static_cast<int>(ju)).size() >= 2;
  std::vector<char> dropped(n, 0);
  for (std::size_t ju = 0; ju < n; ++ju)
    if (!skeleton[ju].deform) {
      dropped[ju] = 1;  // a control joint (a placement root): no bone, no shell
      m.candidate[ju] = 0;
    }
  for (std::size_t ju = 0; ju < n; ++ju) {
    const int j = static_cast<int>(ju);
    if (!chain.children(j).empty() || dropped[ju]) continue;
    for (std::size_t k = 0; k < n; ++k)
      if (k != ju && !chain.children(static_cast<int>(k)).empty() &&
          (pos(static_cast<int>(k)) - pos(j)).norm() <= kCoincident * model_size) {
        dropped[ju] = 1;  // another joint carries on from here: this leaf adds nothing
        m.candidate[ju] = 0;
        break;
      }
    if (dropped[ju]) continue;
    const int prev = chain.previous(j);
    if (!skeleton[ju].module.empty() && prev != j && chain.next(prev) == j) {
      dropped[ju] = 1;  // a template chain's end marker: the last bone (prev -> j) is all there is
      m.candidate[ju] = 0;
      continue;
    }
    const int parent = skeleton[ju].parent;
    if (parent >= 0) {
      const std::vector<int>& r = m.reaches[parent];
      if (std::find(r.begin(), r.end(), j) == r.end()) {
        m.side_leaf[ju] = 1;
        continue;
      }
      // The end of its parent's bone, where other chains carry on (a wrist's `_end` beside the
      // fingers of an imported rig): like a template's end marker, it only ends the bone.
      const std::vector<int>& siblings = chain.children(parent);
      if (std::any_of(siblings.begin(), siblings.end(),
                      [&](int c) { return c != j && !chain.children(c).empty(); })) {
        dropped[ju] = 1;
        m.candidate[ju] = 0;
      }
    }
  }

  m.segments_of.resize(n);
  m.bone_length.assign(n, 0);
  auto add = [&](int o, const Vec3& a, const Vec3& b) {
    m.segments_of[o].push_back(m.segments.size());
    m.segments.push_back({o, a, b, b - a, (b - a).squaredNorm()});
    auto& len = m.bone_length[o];
    len = std::max(len, (b - a).norm());
  };
  for (std::size_t ju = 0; ju < n; ++ju) {
    const int j = static_cast<int>(ju);
    if (!skeleton[ju].deform) continue;
    for (int c : m.reaches[ju]) add(j, pos(j), pos(c));
    if (!chain.children(j).empty() || dropped[ju]) continue;
    const int prev = chain.previous(j);
    const double len = prev != j ? (pos(j) - pos(prev)).norm() : 0.0;
    Vec3 d = Vec3::Zero();
    if (m.aim >= 0)
      d = aim_direction(skeleton, j, m.aim);
    else if (len > eps)
      d = (pos(j) - pos(prev)) / len;
    add(j, pos(j), pos(j) + kLeafLength * len * d);
  }
  return m;
}

// The shells' faces, grouped by shell (a face's vertices all share its first vertex's shell).
struct ShellFaces {
  std::vector<std::uint32_t> start, faces;
};

ShellFaces group_faces(const Mesh& mesh, const Shells& shells) {
  ShellFaces g;
  g.start.assign(shells.count() + 1, 0);
  auto shell_of_face = [&](std::size_t f) -> std::int32_t {
    if (mesh.face_start[f] == mesh.face_start[f + 1]) return -1;
    return shells.shell_of[mesh.face_vertices[mesh.face_start[f]]];
  };
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::int32_t s = shell_of_face(f);
    if (s >= 0) ++g.start[static_cast<std::size_t>(s) + 1];
  }
  for (std::size_t s = 0; s < shells.count(); ++s) g.start[s + 1] += g.start[s];
  reserve_big(g.faces, g.start.back());
  g.faces.resize(g.start.back());
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::int32_t s = shell_of_face(f);
    if (s >= 0) g.faces[fill[s]++] = static_cast<std::uint32_t>(f);
  }
  return g;
}

// The surface samples of a shell: each triangle (faces are fans from their first vertex) split
// into k x k similar triangles, k = ceil(longest edge / spacing) capped at kMaxSplit, a sample at
// each small triangle's centroid weighted by its area. A shell with no area samples its vertices,
// weight 1 each.
void collect_samples(const Mesh& mesh, const Shells& shells, const ShellFaces& faces, std::size_t s,
                     double spacing, std::vector<Vec3>& points, std::vector<double>& weights) {
  points.clear();
  weights.clear();
  double total = 0;
  for (std::uint32_t i = faces.start[s]; i < faces.start[s + 1]; ++i) {
    const std::uint32_t f = faces.faces[i];
    const std::uint32_t b = mesh.face_start[f], e = mesh.face_start[f + 1];
    for (std::uint32_t t = b + 1; t + 1 < e; ++t) {
      const Vec3 pa = position(mesh, mesh.face_vertices[b]);
      const Vec3 pb = position(mesh, mesh.face_vertices[t]);
      const Vec3 pc = position(mesh, mesh.face_vertices[t + 1]);
      const Vec3 ab = pb - pa, ac = pc - pa;
      const double area = 0.5 * ab.cross(ac).norm();
      total += area;
      const double longest =
          std::sqrt(std::max({ab.squaredNorm(), (pc - pb).squaredNorm(), ac.squaredNorm()}));
      int k = 1;
      if (spacing > 0 && longest > spacing)
        k = static_cast<int>(
            std::clamp(std::ceil(longest / spacing), 1.0, static_cast<double>(kMaxSplit)));
      if (k == 1) {
        points.push_back(pa + ab * (1.0 / 3) + ac * (1.0 / 3));
        weights.push_back(area);
        continue;
      }
      const double w = area / (k * k);
      for (int u = 0; u < k; ++u)
        for (int v = 0; v < k - u; ++v) {
          points.push_back(pa + ab * ((u + 1.0 / 3) / k) + ac * ((v + 1.0 / 3) / k));
          weights.push_back(w);
          if (u + v < k - 1) {
            points.push_back(pa + ab * ((u + 2.0 / 3) / k) + ac * ((v + 2.0 / 3) / k));
            weights.push_back(w);
          }
        }
    }
  }
  if (total > 0) return;
  points.clear();
  weights.clear();
  for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
    points.push_back(position(mesh, shells.members[k]));
    weights.push_back(1.0);
  }
}

enum class Kind {
  fit,
  side,
  hub_side,
  hub_pair,
  hub_mate,
  hub_housing,
  fastened,
  nested,
  only_joint
};

struct Decision {
  int joint = -1, second = -1, passed_over = -1, hub = -1, fastened_to = -1, bridge = -1;
  double confidence = 0, share = 0;  // share: phi of the fit, or the hub's share on the parent side
  Kind kind = Kind::fit;
  std::vector<int> order;      // the best allowed joints (up to three), best first
  std::vector<double> scores;  // their area-weighted mean distances
  double passed_over_score = 0, bridge_score = 0;
  bool root_capped = false;
};

struct HubCandidate {
  std::size_t shell;
  double parent_share;
};

std::string pct(double share) {
  return fmt::format("{:.0f}%", 100 * share);
}

}  // namespace

std::vector<ShellAssignment> rigid_bone_fit(const RigidInput& input, const RigidOptions& options) {
  const Mesh& mesh = input.mesh;
  const Shells& shells = input.shells;
  const Skeleton& skeleton = input.skeleton;
  const std::size_t n = skeleton.size();
  std::vector<ShellAssignment> out(shells.count());
  if (n == 0) {
    for (ShellAssignment& a : out) {
      a.confidence = 0;
      a.reason = "the skeleton has no joints";
    }
    rigid_detail::apply_threshold(out, options);
    return out;
  }
  auto name = [&](int j) -> const std::string& { return skeleton[j].id; };
  auto jpos = [&](int j) -> const Vec3& { return skeleton[j].position; };

  // The model's size, as the referee measures it: the diagonal of every position's bounding box.
  Vec3 lo_all = Vec3::Constant(std::numeric_limits<double>::infinity()), hi_all = -lo_all;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    lo_all = lo_all.cwiseMin(position(mesh, static_cast<std::uint32_t>(v)));
    hi_all = hi_all.cwiseMax(position(mesh, static_cast<std::uint32_t>(v)));
  }
  const double model_size = mesh.vertex_count() ? (hi_all - lo_all).norm() : 0.0;
  const double spacing = kSampleSpacing * model_size;

  const rigid_detail::Neighbours chain(skeleton, input.chains);
  const BoneModel bones = build_bones(skeleton, chain, model_size);
  const ShellFaces faces = group_faces(mesh, shells);
  const double inf = std::numeric_limits<double>::infinity();

  std::vector<Decision> decisions(shells.count());
  std::map<int, std::vector<HubCandidate>> hubs;  // by joint, in joint order
  std::vector<double> lower(n), upper(n), sum(n);
  std::vector<char> allowed(n);
  std::vector<double> md(n, inf);  // this shell's mean distances (measured joints only)
  std::vector<Vec3> points;
  std::vector<double> weights, distances;
  std::vector<Vec3> box_lo(shells.count()), box_hi(shells.count()), centre(shells.count());

  for (std::size_t s = 0; s < shells.count(); ++s) {
    Decision& d = decisions[s];
    if (n == 1) {
      d.joint = 0;
      d.kind = Kind::only_joint;
      d.confidence = 1;
      d.order = {0};
      d.scores = {0.0};
      continue;
    }
    // The shell's vertex box: which joints lie inside it.
    Vec3 lo = Vec3::Constant(inf), hi = -lo;
    for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
      lo = lo.cwiseMin(position(mesh, shells.members[k]));
      hi = hi.cwiseMax(position(mesh, shells.members[k]));
    }
    box_lo[s] = lo;
    box_hi[s] = hi;
    auto inside = [&](int j) {
      return (jpos(j).array() >= lo.array()).all() && (jpos(j).array() <= hi.array()).all();
    };

    // The samples, their area centroid and mean distance from it (rho): every bone's mean
    // distance lies within its distance from the centroid +- rho.
    collect_samples(mesh, shells, faces, s, spacing, points, weights);
    const std::size_t ns = points.size();
    double total_weight = 0;
    Vec3 centroid = Vec3::Zero();
    for (std::size_t i = 0; i < ns; ++i) {
      total_weight += weights[i];
      centroid += weights[i] * points[i];
    }
    centroid /= total_weight;
    centre[s] = centroid;
    double rho = 0;
    for (std::size_t i = 0; i < ns; ++i) rho += weights[i] * (points[i] - centroid).norm();
    rho /= total_weight;

    // Measure only the joints that could rank in the best three allowed, or be the nearest of all
    // candidates.
    double third_allowed[3] = {inf, inf, inf}, first_candidate = inf;
    for (std::size_t j = 0; j < n; ++j) {
      allowed[j] = bones.candidate[j] && (!bones.side_leaf[j] || inside(static_cast<int>(j)));
      lower[j] = upper[j] = inf;
      if (!bones.candidate[j] || bones.segments_of[j].empty()) continue;
      const double dc = bone_distance(bones, j, centroid);
      lower[j] = std::max(0.0, dc - rho);
      upper[j] = dc + rho;
      first_candidate = std::min(first_candidate, upper[j]);
      if (allowed[j]) {
        double u = upper[j];
        for (double& t : third_allowed)
          if (u < t) std::swap(u, t);
      }
    }
    const double limit = std::max(third_allowed[2], first_candidate);
    std::vector<int> measure;
    for (std::size_t j = 0; j < n; ++j) {
      if (bones.candidate[j] && lower[j] <= limit) measure.push_back(static_cast<int>(j));
      sum[j] = 0;
    }

    // Pass 1: area-weighted mean distance of the surface to each measured joint's bone; the
    // per-sample distances are kept for pass 2 while they fit in a modest buffer.
    const std::size_t nm = measure.size();
    const bool keep = ns * nm <= kKeptDistances;
    if (keep) distances.resize(ns * nm);
    for (std::size_t i = 0; i < ns; ++i) {
      const Vec3& p = points[i];
      const double w = weights[i];
      for (std::size_t q = 0; q < nm; ++q) {
        const double best = bone_distance(bones, static_cast<std::size_t>(measure[q]), p);
        sum[measure[q]] += w * best;
        if (keep) distances[i * nm + q] = best;
      }
    }
    for (int j : measure) md[j] = sum[j] / total_weight;
    auto better = [&](int x, int y) {
      const double a = md[x], b = md[y];
      return a < b || (a == b && x < y);
    };
    for (int j : measure)
      if (allowed[j]) d.order.push_back(j);
    std::sort(d.order.begin(), d.order.end(), better);
    int nearest = -1;
    for (int j : measure)
      if (nearest < 0 || better(j, nearest)) nearest = j;
    if (d.order.empty()) {  // nothing allowed has a bone: the nearest joint by position
      d.joint = rigid_detail::nearest_deforming_joint(skeleton, centroid);
      d.order = {d.joint};
      d.scores = {(centroid - jpos(d.joint)).norm()};
      d.confidence = 0;
      continue;
    }
    if (d.order.size() > 3) d.order.resize(3);
    for (int j : d.order) d.scores.push_back(md[j]);
    d.passed_over_score = md[nearest];
    d.joint = d.order[0];
    d.second = d.order.size() > 1 ? d.order[1] : -1;

    // The hub test needs the joint C nearest the centroid among the best three's joints that sit
    // inside the shell, end a bone P -> C of the best three, and are no shorter than the shell.
    int hub = -1, hub_parent = -1;
    double hub_distance = inf;
    const std::size_t top = std::min<std::size_t>(3, d.order.size());
    auto in_top = [&](int j) {
      return std::find(d.order.begin(), d.order.begin() + static_cast<long>(top), j) !=
             d.order.begin() + static_cast<long>(top);
    };
    for (std::size_t t = 0; t < top; ++t) {
      const int c = d.order[t];
      const int p = chain.previous(c);
      if (p == c || !in_top(p)) continue;
      const std::vector<int>& r = bones.reaches[p];
      if (std::find(r.begin(), r.end(), c) == r.end() || !inside(c)) continue;
      const double lp = (jpos(c) - jpos(p)).norm();
      const Vec3 axis = lp > 0 ? Vec3((jpos(c) - jpos(p)) / lp) : Vec3::Zero();
      double umin = inf, umax = -inf;
      for (std::uint32_t k = shells.start[s]; k < shells.start[s + 1]; ++k) {
        const double u = (position(mesh, shells.members[k]) - jpos(c)).dot(axis);
        umin = std::min(umin, u);
        umax = std::max(umax, u);
      }
      if (umax - umin > kHubSize * (lp + bones.bone_length[c])) continue;
      const double dist = (centroid - jpos(c)).norm();
      if (dist < hub_distance) {
        hub_distance = dist;
        hub = c;
        hub_parent = p;
      }
    }

    // Pass 2: the shares of the surface nearer one bone than another.
    double near_winner = 0, near_parent = 0;
    auto slot = [&](int j) {
      return static_cast<std::size_t>(std::find(measure.begin(), measure.end(), j) -
                                      measure.begin());
    };
    const std::size_t qa = slot(d.joint), qb = d.second >= 0 ? slot(d.second) : 0;
    const std::size_t qp = hub >= 0 ? slot(hub_parent) : 0, qc = hub >= 0 ? slot(hub) : 0;
    auto sample_distance = [&](std::size_t i, std::size_t q) {
      return keep ? distances[i * nm + q]
                  : bone_distance(bones, static_cast<std::size_t>(measure[q]), points[i]);
    };
    if (d.second >= 0 || hub >= 0)
      for (std::size_t i = 0; i < ns; ++i) {
        if (d.second >= 0) {  // a sample equally near both bones counts half to each
          const double da = sample_distance(i, qa), db = sample_distance(i, qb);
          if (da < db)
            near_winner += weights[i];
          else if (da == db)
            near_winner += 0.5 * weights[i];
        }
        if (hub >= 0 && sample_distance(i, qp) < sample_distance(i, qc)) near_parent += weights[i];
      }
    if (d.second < 0) {
      d.share = 1;
      d.confidence = 1;
    } else {
      d.share = near_winner / total_weight;
      const double m1 = md[d.joint], m2 = md[d.second];
      const double ratio = m2 > 0 ? m1 / m2 : 1.0;
      d.confidence = std::clamp(2 * d.share - 1 + (1 - ratio), 0.0, 1.0);
    }
    if (bones.branching_root[d.joint] && d.second >= 0)
      d.confidence = std::min(d.confidence, kRootCap), d.root_capped = true;
    if (nearest != d.joint) {
      d.kind = Kind::side;
      d.passed_over = nearest;  // capped below if nothing else goes to that side joint
    }
    if (hub >= 0) {
      const double share = near_parent / total_weight;
      if (share >= kHubLow && share <= 1 - kHubLow) hubs[hub].push_back({s, share});
    }
  }

  // Step 3: hubs, joint by joint.
  for (auto& [c, list] : hubs) {
    const int p = chain.previous(c);
    std::vector<HubCandidate> centred, offset;
    for (const HubCandidate& h : list)
      (std::abs(h.parent_share - 0.5) <= kHubCentred ? centred : offset).push_back(h);
    bool parent_side = false, child_side = false;
    auto set = [&](const HubCandidate& h, int joint, double confidence, Kind kind) {
      Decision& d = decisions[h.shell];
      d.joint = joint;
      d.second = joint == p ? c : p;
      d.hub = c;
      d.share = h.parent_share;
      d.confidence = confidence;
      d.kind = kind;
    };
    for (const HubCandidate& h : offset) {
      const int joint = h.parent_share > 0.5 ? p : c;
      (joint == p ? parent_side : child_side) = true;
      set(h, joint, 0.5 + std::abs(h.parent_share - 0.5), Kind::hub_side);
    }
    if (centred.size() >= 2 && !parent_side && !child_side) {
      std::sort(centred.begin(), centred.end(), [](const HubCandidate& a, const HubCandidate& b) {
        return a.parent_share > b.parent_share ||
               (a.parent_share == b.parent_share && a.shell < b.shell);
      });
      const double gap = centred[0].parent_share - centred[1].parent_share;
      for (std::size_t i = 0; i < centred.size(); ++i)
        set(centred[i], i == 0 ? p : c, 0.55 + std::min(0.35, 2 * gap), Kind::hub_pair);
    } else {
      for (const HubCandidate& h : centred) {
        if (parent_side && !child_side)
          set(h, c, 0.65, Kind::hub_mate);
        else if (child_side && !parent_side)
          set(h, p, 0.65, Kind::hub_mate);
        else
          set(h, p, 0.6, Kind::hub_housing);
      }
    }
  }

  // Steps 4 to 6 look at how the shells' boxes sit in one another.
  const double tiny = 1e-9 * std::max(model_size, 1e-300);
  auto diagonal = [&](std::size_t s) { return (box_hi[s] - box_lo[s]).norm(); };
  auto share_inside = [&](std::size_t a, std::size_t b) {  // the share of a's box inside b's
    double share = 1;
    for (int k = 0; k < 3; ++k) {
      const double extent = box_hi[a][k] - box_lo[a][k];
      const double overlap =
          std::min(box_hi[a][k], box_hi[b][k]) - std::max(box_lo[a][k], box_lo[b][k]);
      if (overlap < -tiny) return 0.0;
      share *= extent > tiny ? std::max(0.0, overlap) / extent : 1.0;
    }
    return share;
  };
  auto box_inside = [&](std::size_t a, std::size_t b) {  // a's box within b's
    return (box_lo[a].array() >= box_lo[b].array() - tiny).all() &&
           (box_hi[a].array() <= box_hi[b].array() + tiny).all();
  };
  // A uniform grid over the shells' boxes, so that finding the boxes that meet one box looks at
  // its neighbourhood only: each box is listed in every cell it covers (cells about as large as
  // the typical box), except boxes that would cover more than kGridMaxCells cells, which every
  // query checks.
  constexpr std::size_t kGridMaxCells = 64;
  const std::size_t shell_count = shells.count();
  Vec3 grid_lo = Vec3::Constant(inf), grid_hi = -grid_lo;
  std::vector<double> extents(shell_count);
  for (std::size_t s = 0; s < shell_count; ++s) {
    grid_lo = grid_lo.cwiseMin(box_lo[s]);
    grid_hi = grid_hi.cwiseMax(box_hi[s]);
    extents[s] = (box_hi[s] - box_lo[s]).maxCoeff();
  }
  double cell = std::max(model_size, tiny);
  if (shell_count > 0) {
    std::nth_element(extents.begin(), extents.begin() + static_cast<long>(shell_count / 2),
                     extents.end());
    const Vec3 span = (grid_hi - grid_lo).cwiseMax(Vec3::Constant(tiny));
    // At least the median box, and no more cells than about eight per shell.
    cell = std::max({extents[shell_count / 2],
                     std::cbrt(span.prod() / (8.0 * static_cast<double>(shell_count))), tiny});
  }
  std::array<long, 3> dims{1, 1, 1};
  for (int k = 0; k < 3 && shell_count > 0; ++k)
    dims[k] = std::clamp(static_cast<long>((grid_hi[k] - grid_lo[k]) / cell) + 1, 1L, 1L << 10);
  auto cell_of = [&](double x, int k) {
    const long c = static_cast<long>(std::floor((x - grid_lo[k]) / cell));
    return std::clamp(c, 0L, dims[k] - 1);
  };
  auto cell_range = [&](const Vec3& lo, const Vec3& hi) {
    std::array<long, 6> r{};
    for (int k = 0; k < 3; ++k) {
      r[k] = cell_of(lo[k] - tiny, k);
      r[k + 3] = cell_of(hi[k] + tiny, k);
    }
    return r;
  };
  auto cells_in = [](const std::array<long, 6>& r) {
    return static_cast<std::size_t>((r[3] - r[0] + 1) * (r[4] - r[1] + 1) * (r[5] - r[2] + 1));
  };
  const std::size_t cell_count = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  std::vector<std::uint32_t> cell_start(cell_count + 1, 0), cell_items, large;
  {
    auto for_cells = [&](std::size_t s, auto&& f) {
      const std::array<long, 6> r = cell_range(box_lo[s], box_hi[s]);
      for (long z = r[2]; z <= r[5]; ++z)
        for (long y = r[1]; y <= r[4]; ++y)
          for (long x = r[0]; x <= r[3]; ++x)
            f(static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x));
    };
    std::vector<char> is_large(shell_count, 0);
    for (std::size_t s = 0; s < shell_count; ++s) {
      if (cells_in(cell_range(box_lo[s], box_hi[s])) > kGridMaxCells) {
        is_large[s] = 1;
        large.push_back(static_cast<std::uint32_t>(s));
        continue;
      }
      for_cells(s, [&](std::size_t c) { ++cell_start[c + 1]; });
    }
    for (std::size_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
    cell_items.resize(cell_start[cell_count]);
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t s = 0; s < shell_count; ++s)
      if (!is_large[s])
        for_cells(s, [&](std::size_t c) { cell_items[fill[c]++] = static_cast<std::uint32_t>(s); });
  }
  std::vector<std::uint32_t> seen(shell_count, 0);
  std::uint32_t query = 0;
  auto boxes_meet = [&](std::size_t a, std::size_t b) {
    return (box_lo[a].array() <= box_hi[b].array() + tiny).all() &&
           (box_hi[a].array() >= box_lo[b].array() - tiny).all();
  };
  // Every other shell whose box meets s's, in increasing shell order.
  std::vector<std::size_t> met_shells;
  auto overlapping = [&](std::size_t s, auto&& visit) {
    if (++query == 0) {  // the stamps wrapped around: start afresh
      std::fill(seen.begin(), seen.end(), 0);
      query = 1;
    }
    met_shells.clear();
    auto consider = [&](std::uint32_t t) {
      if (t == s || seen[t] == query) return;
      seen[t] = query;
      if (boxes_meet(s, t)) met_shells.push_back(t);
    };
    const std::array<long, 6> r = cell_range(box_lo[s], box_hi[s]);
    for (long z = r[2]; z <= r[5]; ++z)
      for (long y = r[1]; y <= r[4]; ++y)
        for (long x = r[0]; x <= r[3]; ++x) {
          const std::size_t c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
          for (std::uint32_t i = cell_start[c]; i < cell_start[c + 1]; ++i) consider(cell_items[i]);
        }
    for (std::uint32_t t : large) consider(t);
    std::sort(met_shells.begin(), met_shells.end());
    for (std::size_t t : met_shells) visit(t);  // (visit must not query again)
  };

  // Step 4: pieces fastened to a larger one. A fit that is a near tie between two bones (a jaw
  // between the neck's bone and the head's, an ear beside the head's top) follows the larger piece
  // its box sits in, when that piece goes to the other of the two and is itself sure.
  {
    std::vector<int> joint_before(shells.count());
    std::vector<double> confidence_before(shells.count());
    for (std::size_t s = 0; s < shells.count(); ++s) {
      joint_before[s] = decisions[s].joint;
      confidence_before[s] = decisions[s].confidence;
    }
    for (std::size_t s = 0; s < shells.count(); ++s) {
      Decision& d = decisions[s];
      if (d.kind != Kind::fit || d.second < 0 || d.scores.size() < 2) continue;
      if (!(d.scores[1] <= kFastenTie * d.scores[0])) continue;
      double best_inside = 0;
      std::size_t best = shells.count();
      overlapping(s, [&](std::size_t t) {
        if ((joint_before[t] != d.second && joint_before[t] != d.joint) ||
            confidence_before[t] < options.review_threshold)
          return;
        if (diagonal(t) < kFastenLarger * diagonal(s)) return;
        const double inside = share_inside(s, t);
        // The larger piece holding most of this one decides; between equal holds, the one on the
        // fit's own joint, then the lower shell.
        const bool own = joint_before[t] == d.joint;
        const bool best_own = best < shells.count() && joint_before[best] == d.joint;
        if (inside > best_inside ||
            (inside == best_inside && (own > best_own || (own == best_own && t < best)))) {
          best_inside = inside;
          best = t;
        }
      });
      if (best == shells.count() || best_inside < kFastenInside) continue;
      if (joint_before[best] != d.joint) {
        std::swap(d.joint, d.second);
        std::swap(d.order[0], d.order[1]);
        std::swap(d.scores[0], d.scores[1]);
      }
      d.kind = Kind::fastened;
      d.fastened_to = static_cast<int>(best);
      d.share = best_inside;
      d.confidence =
          std::max(joint_before[best] == d.joint ? d.confidence : 0.0, kFastenConfidence);
    }
  }

  // Step 5: a side joint nothing goes to, and a piece nested in another. An eye disc in its socket
  // is concentric with it and equally far from every bone; what tells it apart is that it sits
  // inside a larger piece of the same joint and holds no piece itself. Such an innermost piece goes
  // to a side joint of that joint (an eye or look-at joint) that would otherwise move nothing, when
  // the side joint is nearer to it than its joint's bone.
  std::vector<char> used(n, 0);
  for (const Decision& d : decisions) used[d.joint] = 1;
  std::vector<int> idle_side;
  for (std::size_t j = 0; j < n; ++j)
    if (bones.candidate[j] && bones.side_leaf[j] && !used[j] && skeleton[j].parent >= 0)
      idle_side.push_back(static_cast<int>(j));
  if (!idle_side.empty()) {
    std::vector<int> joint_before(shells.count());
    for (std::size_t s = 0; s < shells.count(); ++s) joint_before[s] = decisions[s].joint;
    for (std::size_t s = 0; s < shells.count(); ++s) {
      Decision& d = decisions[s];
      if (d.kind != Kind::fit && d.kind != Kind::side) continue;
      bool has_idle_child = false;
      for (int l : idle_side) has_idle_child |= skeleton[l].parent == d.joint;
      if (!has_idle_child) continue;
      int container = -1;
      bool innermost = true;
      overlapping(s, [&](std::size_t t) {
        if (joint_before[t] == d.joint && diagonal(t) > diagonal(s) && box_inside(s, t) &&
            (container < 0 || t < static_cast<std::size_t>(container)))
          container = static_cast<int>(t);
        if (diagonal(t) < diagonal(s) && box_inside(t, s)) innermost = false;
      });
      if (container < 0 || !innermost) continue;
      const double bone = bone_distance(bones, static_cast<std::size_t>(d.joint), centre[s]);
      int pick = -1;
      double pick_distance = inf;
      for (int l : idle_side) {
        if (skeleton[l].parent != d.joint) continue;
        const double dl = (centre[s] - jpos(l)).norm();
        if (dl < bone && dl < pick_distance) {
          pick = l;
          pick_distance = dl;
        }
      }
      if (pick < 0) continue;
      d.second = d.joint;
      d.joint = pick;
      d.kind = Kind::nested;
      d.fastened_to = container;
      d.confidence = kNestedConfidence;
      d.order.insert(d.order.begin(), pick);
      d.scores.insert(d.scores.begin(), pick_distance);
    }
    for (const Decision& d : decisions) used[d.joint] = 1;
  }
  // A nearer side joint that was passed over and moves nothing may have been meant for this
  // shell: ask.
  for (Decision& d : decisions)
    if (d.kind == Kind::side && !used[d.passed_over])
      d.confidence = std::min(d.confidence, kSideCap);

  // Step 6: a piece that bridges larger pieces moving with two different joints (a collar between
  // the body and the head, a tube between two housings) may be fastened to either: ask. It bridges
  // them when it meets each (a share of its box inside theirs) at places apart from each other
  // (the two overlaps are disjoint along some axis); a piece that only leans on two neighbours at
  // one place does not.
  for (std::size_t s = 0; s < shells.count(); ++s) {
    Decision& d = decisions[s];
    // A hub is decided by its two sides already (step 3), and a fastened piece by its container.
    if (d.kind != Kind::fit && d.kind != Kind::side) continue;
    struct Met {
      int joint;
      double share;
      Vec3 lo, hi;  // the overlap of the two boxes
    };
    std::vector<Met> met;
    overlapping(s, [&](std::size_t t) {
      if (diagonal(t) < diagonal(s)) return;
      const double share = share_inside(s, t);
      if (share < kBridgeInside) return;
      met.push_back({decisions[t].joint, share, box_lo[s].cwiseMax(box_lo[t]),
                     box_hi[s].cwiseMin(box_hi[t])});
    });
    int other = -1;
    double other_share = -1;
    for (std::size_t x = 0; x < met.size(); ++x)
      for (std::size_t y = x + 1; y < met.size(); ++y) {
        if (met[x].joint == met[y].joint) continue;
        bool apart = false;
        for (int k = 0; k < 3; ++k)
          apart |= met[x].hi[k] < met[y].lo[k] - tiny || met[y].hi[k] < met[x].lo[k] - tiny;
        if (!apart) continue;
        for (const Met* m : {&met[x], &met[y]})
          if (m->joint != d.joint &&
              (m->share > other_share || (m->share == other_share && m->joint < other))) {
            other = m->joint;
            other_share = m->share;
          }
      }
    if (other < 0) continue;
    d.bridge = other;
    d.bridge_score = bone_distance(bones, static_cast<std::size_t>(other), centre[s]);
    if (!(d.bridge_score < inf)) d.bridge_score = (centre[s] - jpos(other)).norm();
    d.confidence = std::min(d.confidence, kBridgeCap);
  }

  // Assignments: candidates best first (the decision's two, then the rest by distance).
  for (std::size_t s = 0; s < shells.count(); ++s) {
    const Decision& d = decisions[s];
    ShellAssignment& a = out[s];
    a.joint = d.joint;
    a.confidence = d.confidence;
    auto add_candidate = [&](int j) {
      if (j < 0 || std::find(a.candidates.begin(), a.candidates.end(), j) != a.candidates.end())
        return;
      a.candidates.push_back(j);
      double score = j == d.passed_over ? d.passed_over_score
                     : j == d.bridge    ? d.bridge_score
                                        : inf;
      for (std::size_t k = 0; k < d.order.size(); ++k)
        if (d.order[k] == j) score = d.scores[k];
      a.candidate_scores.push_back(score);
    };
    add_candidate(d.joint);
    add_candidate(d.bridge >= 0 ? d.bridge : d.kind == Kind::side ? d.passed_over : d.second);
    for (int j : d.order)
      if (a.candidates.size() < 3) add_candidate(j);
    const std::string& joint = name(d.joint);
    switch (d.kind) {
      case Kind::only_joint:
        a.reason = "the skeleton's only joint";
        break;
      case Kind::fit:
        if (d.second < 0)
          a.reason = fmt::format("{}'s bone is the only one near", joint);
        else
          a.reason = fmt::format(
              "{}'s bone fits best: {} of the surface is nearer to it than to {}'s (mean distance "
              "{} vs {})",
              joint, pct(d.share), name(d.second), rigid_detail::short_number(d.scores[0]),
              rigid_detail::short_number(d.scores[1]));
        break;
      case Kind::side:
        a.reason = fmt::format(
            "{} is nearer but is a side joint that does not reach into the shell; {}'s bone fits "
            "best",
            name(d.passed_over), joint);
        break;
      case Kind::hub_side:
        a.reason = fmt::format("straddles joint {} with {} of its surface on {}'s side",
                               name(d.hub), pct(d.joint == d.hub ? 1 - d.share : d.share), joint);
        break;
      case Kind::hub_pair:
        a.reason = d.joint == d.hub
                       ? fmt::format(
                             "one of the pieces centred on joint {}; another reaches further "
                             "toward {}, so this one goes with {}",
                             name(d.hub), name(d.second), joint)
                       : fmt::format(
                             "of the pieces centred on joint {} this one reaches furthest toward "
                             "{} ({} of its surface), so it goes with {}",
                             name(d.hub), joint, pct(d.share), joint);
        break;
      case Kind::hub_mate:
        a.reason = fmt::format(
            "centred on joint {}; the piece beside it goes with {}, so this one goes with {}",
            name(d.hub), name(d.second), joint);
        break;
      case Kind::fastened:
        a.reason = fmt::format(
            "sits in the larger piece #{} ({} of its box inside it), which goes with {}; its own "
            "fit is a near tie ({}'s bone {} vs {}'s {})",
            d.fastened_to, pct(d.share), joint, name(d.second),
            rigid_detail::short_number(d.scores[1]), joint,
            rigid_detail::short_number(d.scores[0]));
        break;
      case Kind::nested:
        a.reason = fmt::format(
            "nested in the larger piece #{}, which goes with {}; {} moves nothing else and is "
            "nearer than {}'s bone",
            d.fastened_to, name(d.second), joint, name(d.second));
        break;
      case Kind::hub_housing:
        a.reason = fmt::format(
            "centred on joint {}: the housing at the end of {}'s bone, so it goes with {}",
            name(d.hub), joint, joint);
        break;
    }
  }
  for (std::size_t s = 0; s < shells.count(); ++s) {
    const Decision& d = decisions[s];
    if (d.root_capped && d.joint == d.order.front() && bones.branching_root[d.joint])
      out[s].reason += fmt::format(
          "; {} is a branching root, and whether a root carries a piece is the rig's convention",
          name(d.joint));
    if (d.bridge >= 0)
      out[s].reason += fmt::format(
          "; it also reaches into a larger piece that goes with {}, so it may be fastened to that",
          name(d.bridge));
  }
  rigid_detail::apply_threshold(out, options);
  return out;
}

}  // namespace autorig

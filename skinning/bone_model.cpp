// The bone model (bone_model.h): the aim axis, where each bone reaches, which joints may take a
// shell, and the segments.
#include "skinning/bone_model.h"

#include <algorithm>
#include <array>

namespace autorig::bone_fit {
namespace {

using rigid_detail::Neighbours;

constexpr double kAimTolerance = 0.99;    // cos: a child lies along the tested axis
constexpr double kMainCosAim = 0.9;       // cos: a branch child the aim axis points at
constexpr double kMainCosPrevious = 0.5;  // cos: without an aim axis, a child continuing the chain
constexpr double kMainTie = 0.05;         // children this close to the best one are reached too
constexpr double kLeafLength = 1.0;       // a leaf's segment, in lengths of its parent bone
constexpr double kCoincident = 1e-6;      // joints this close (x model size) are at one place

Vec3 unit(const Vec3& v) {
  const double n = v.norm();
  return n > 1e-300 ? Vec3(v / n) : Vec3::Zero();
}

// The aim axis: the signed local axis that points at the children of at least half the joints;
// -1 when none does. Children within `eps` of their parent have no direction and do not vote.
int find_aim_axis(const Skeleton& skeleton, const Neighbours& chain, double eps) {
  std::array<int, 6> votes{};
  int total = 0;
  for (int j = 0; j < static_cast<int>(skeleton.size()); ++j)
    for (int c : chain.children(j)) {
      const Vec3 d = skeleton[c].position - skeleton[j].position;
      const double len = d.norm();
      if (len <= eps) continue;
      ++total;
      for (int k = 0; k < 6; ++k)
        if (aim_direction(skeleton, j, k).dot(d / len) >= kAimTolerance) ++votes[k];
    }
  if (total == 0) return -1;
  const auto best = std::max_element(votes.begin(), votes.end());
  return 2 * *best >= total ? static_cast<int>(best - votes.begin()) : -1;
}

// Where joint j's bone reaches: its chain's next joint; at a branch, the children in the aim
// direction (or, without an aim axis, continuing from the previous joint); failing that a root's
// largest subtree, or every child of a joint that has a parent.
std::vector<int> bone_reach(const Skeleton& skeleton, const Neighbours& chain, int aim,
                            const std::vector<int>& subtree, int j, double eps) {
  if (chain.next(j) != j) return {chain.next(j)};
  const std::vector<int>& kids = chain.children(j);
  if (kids.empty()) return {};
  auto pos = [&](int k) -> const Vec3& { return skeleton[k].position; };
  Vec3 ref = Vec3::Zero();
  double threshold = 2;
  if (aim >= 0) {
    ref = aim_direction(skeleton, j, aim);
    threshold = kMainCosAim;
  } else if (chain.previous(j) != j && (pos(j) - pos(chain.previous(j))).norm() > eps) {
    ref = unit(pos(j) - pos(chain.previous(j)));
    threshold = kMainCosPrevious;
  }
  std::vector<int> reach;
  if (threshold <= 1) {
    double best = -2;
    for (int c : kids) best = std::max(best, unit(pos(c) - pos(j)).dot(ref));
    if (best >= threshold)
      for (int c : kids)
        if (unit(pos(c) - pos(j)).dot(ref) >= best - kMainTie) reach.push_back(c);
  }
  if (!reach.empty()) return reach;
  if (skeleton[j].parent >= 0) return kids;
  int pick = kids.front();
  for (int c : kids)
    if (subtree[c] > subtree[pick]) pick = c;
  return {pick};
}

enum class LeafRole { takes_shells, side, dropped };

// What leaf j (a deforming joint without children) is for: nothing (it only ends a bone, or lies
// where another joint carries on), a side branch of its parent, or a bone of its own.
LeafRole leaf_role(const Skeleton& skeleton, const Neighbours& chain,
                   const std::vector<std::vector<int>>& reaches, double model_size, int j) {
  const std::size_t ju = j;
  if (carried_on_elsewhere(skeleton, chain, j, model_size))
    return LeafRole::dropped;  // another joint carries on from here: this leaf adds nothing
  if (skeleton[ju].chain_end_marker)
    return LeafRole::dropped;  // a template chain's end marker: its chain's last bone stops here
  const int parent = skeleton[j].parent;
  if (parent < 0) return LeafRole::takes_shells;
  const std::vector<int>& r = reaches[parent];
  if (std::find(r.begin(), r.end(), j) == r.end()) return LeafRole::side;
  // The end of its parent's bone, where other chains carry on (a wrist's `_end` beside the
  // fingers of an imported rig): like a template's end marker, it only ends the bone.
  const std::vector<int>& siblings = chain.children(parent);
  if (std::any_of(siblings.begin(), siblings.end(),
                  [&](int c) { return c != j && !chain.children(c).empty(); }))
    return LeafRole::dropped;
  return LeafRole::takes_shells;
}

// candidate, side_leaf and branching_root of every joint (needs the reaches).
void mark_shell_takers(const Skeleton& skeleton, const Neighbours& chain, double model_size,
                       BoneModel& m) {
  const std::size_t n = skeleton.size();
  m.candidate.assign(n, 1);
  m.side_leaf.assign(n, 0);
  m.branching_root.assign(n, 0);
  for (int j = 0; j < static_cast<int>(n); ++j) {
    m.branching_root[j] = skeleton[j].parent < 0 && chain.children(j).size() >= 2;
    if (!skeleton[j].deform) {
      m.candidate[j] = 0;  // a control joint (a placement root): no bone, no shell
      continue;
    }
    if (!chain.children(j).empty()) continue;
    const LeafRole role = leaf_role(skeleton, chain, m.reaches, model_size, j);
    m.candidate[j] = role != LeafRole::dropped;
    m.side_leaf[j] = role == LeafRole::side;
  }
}

// Each deforming joint's segments: one to every joint its bone reaches, and for a leaf that may
// take a shell one of its parent bone's length along its aim (or the chain's) direction.
void add_segments(const Skeleton& skeleton, const Neighbours& chain, double eps, BoneModel& m) {
  m.segments_of.resize(skeleton.size());
  m.bone_length.assign(skeleton.size(), 0);
  auto pos = [&](int k) -> const Vec3& { return skeleton[k].position; };
  auto add = [&](int o, const Vec3& a, const Vec3& b) {
    m.segments_of[o].push_back(m.segments.size());
    m.segments.push_back({o, a, b, b - a, (b - a).squaredNorm()});
    auto& len = m.bone_length[o];
    len = std::max(len, (b - a).norm());
  };
  for (int j = 0; j < static_cast<int>(skeleton.size()); ++j) {
    if (!skeleton[j].deform) continue;
    for (int c : m.reaches[j]) add(j, pos(j), pos(c));
    if (!chain.children(j).empty() || !m.candidate[j]) continue;
    const int prev = chain.previous(j);
    const double len = prev != j ? (pos(j) - pos(prev)).norm() : 0.0;
    Vec3 d = Vec3::Zero();
    if (m.aim >= 0)
      d = aim_direction(skeleton, j, m.aim);
    else if (len > eps)
      d = (pos(j) - pos(prev)) / len;
    add(j, pos(j), pos(j) + kLeafLength * len * d);
  }
}

}  // namespace

bool carried_on_elsewhere(const Skeleton& skeleton, const Neighbours& chain, int j,
                          double model_size) {
  for (std::size_t k = 0; k < skeleton.size(); ++k)
    if (static_cast<int>(k) != j && !chain.children(static_cast<int>(k)).empty() &&
        (skeleton[k].position - skeleton[j].position).norm() <= kCoincident * model_size)
      return true;
  return false;
}

Vec3 aim_direction(const Skeleton& skeleton, int joint, int aim) {
  const Mat3 r = skeleton[joint].orientation.toRotationMatrix();
  return r.col(aim / 2) * (aim % 2 == 0 ? 1.0 : -1.0);
}

std::vector<int> subtree_sizes(const Skeleton& skeleton) {
  std::vector<int> subtree(skeleton.size(), 1);
  for (std::size_t j = skeleton.size(); j-- > 0;)
    if (skeleton[j].parent >= 0) subtree[skeleton[j].parent] += subtree[j];
  return subtree;
}

BoneModel build_bone_model(const Skeleton& skeleton, const Neighbours& chain, double model_size) {
  const double eps = 1e-9 * model_size;
  BoneModel m;
  m.aim = find_aim_axis(skeleton, chain, eps);
  const std::vector<int> subtree = subtree_sizes(skeleton);
  m.reaches.resize(skeleton.size());
  for (int j = 0; j < static_cast<int>(skeleton.size()); ++j)
    m.reaches[j] = bone_reach(skeleton, chain, m.aim, subtree, j, eps);
  mark_shell_takers(skeleton, chain, model_size, m);
  add_segments(skeleton, chain, eps, m);
  return m;
}

}  // namespace autorig::bone_fit

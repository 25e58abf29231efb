// Step 3 of bone_fit, hubs: a shell centred on a joint C that its bone P -> C ends at (a ball, a
// housing, a fork) is split by the surface it has on each side of C. One clearly on a side goes
// there; shells centred on C go to the other side than a piece clearly on one side (mating parts
// of one hinge); two or more centred ones are split, the one reaching furthest toward P to P, the
// rest to C; a lone centred one is the housing at the end of P's bone and goes to P.
#include <algorithm>
#include <cmath>
#include <limits>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit {
namespace {

constexpr double kHubLow = 0.25;      // a hub has at least this share of its surface on each side
constexpr double kHubCentred = 0.15;  // |share - 0.5| up to this: centred on the joint
constexpr double kHubSize = 1.0;      // a hub is no longer than the two bones meeting at it

// The shell's extent along `axis` from `origin`.
double extent_along(const Mesh& mesh, const Shells& shells, std::size_t shell, const Vec3& origin,
                    const Vec3& axis) {
  const double inf = std::numeric_limits<double>::infinity();
  double umin = inf, umax = -inf;
  for (std::uint32_t k = shells.start[shell]; k < shells.start[shell + 1]; ++k) {
    const double u = (rigid_detail::position(mesh, shells.members[k]) - origin).dot(axis);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
  }
  return umax - umin;
}

// The hub joint's shells, the parent side's, and how sure: one place sets all of a hub's fields.
struct HubDecider {
  int hub, parent;
  std::vector<Decision>& decisions;
  void set(const HubCandidate& h, int joint, double confidence, Kind kind) const {
    Decision& d = decisions[h.shell];
    d.joint = joint;
    d.second = joint == parent ? hub : parent;
    d.hub = hub;
    d.share = h.parent_share;
    d.confidence = confidence;
    d.kind = kind;
  }
};

// Two or more centred shells and none clearly on a side: the one reaching furthest toward the
// parent goes to it, the rest to the hub.
void split_centred(std::vector<HubCandidate> centred, const HubDecider& decide) {
  std::sort(centred.begin(), centred.end(), [](const HubCandidate& a, const HubCandidate& b) {
    return a.parent_share > b.parent_share ||
           (a.parent_share == b.parent_share && a.shell < b.shell);
  });
  const double gap = centred[0].parent_share - centred[1].parent_share;
  for (std::size_t i = 0; i < centred.size(); ++i)
    decide.set(centred[i], i == 0 ? decide.parent : decide.hub, confidence::hub_pair(gap),
               Kind::hub_pair);
}

void decide_hub(int c, int p, const std::vector<HubCandidate>& list,
                std::vector<Decision>& decisions) {
  const HubDecider decide{c, p, decisions};
  std::vector<HubCandidate> centred, offset;
  for (const HubCandidate& h : list)
    (std::abs(h.parent_share - 0.5) <= kHubCentred ? centred : offset).push_back(h);
  bool parent_side = false, child_side = false;
  for (const HubCandidate& h : offset) {
    const int joint = h.parent_share > 0.5 ? p : c;
    (joint == p ? parent_side : child_side) = true;
    decide.set(h, joint, confidence::hub_side(h.parent_share), Kind::hub_side);
  }
  if (centred.size() >= 2 && !parent_side && !child_side) {
    split_centred(centred, decide);
    return;
  }
  for (const HubCandidate& h : centred) {
    if (parent_side && !child_side)
      decide.set(h, c, confidence::hub_mate(), Kind::hub_mate);
    else if (child_side && !parent_side)
      decide.set(h, p, confidence::hub_mate(), Kind::hub_mate);
    else
      decide.set(h, p, confidence::hub_housing(), Kind::hub_housing);
  }
}

}  // namespace

Hub find_hub(const Mesh& mesh, const Shells& shells, std::size_t shell, const Box& box,
             const Vec3& centre, const std::vector<int>& order, const Skeleton& skeleton,
             const rigid_detail::Neighbours& chain, const BoneModel& bones) {
  Hub hub;
  double hub_distance = std::numeric_limits<double>::infinity();
  auto in_order = [&](int j) { return std::find(order.begin(), order.end(), j) != order.end(); };
  for (int c : order) {
    const int p = chain.previous(c);
    if (p == c || !in_order(p)) continue;
    const std::vector<int>& r = bones.reaches[p];
    const Vec3& jc = skeleton[c].position;
    if (std::find(r.begin(), r.end(), c) == r.end() || !contains(box, jc)) continue;
    const double lp = (jc - skeleton[p].position).norm();
    const Vec3 axis = lp > 0 ? Vec3((jc - skeleton[p].position) / lp) : Vec3::Zero();
    if (extent_along(mesh, shells, shell, jc, axis) > kHubSize * (lp + bones.bone_length[c]))
      continue;
    const double dist = (centre - jc).norm();
    if (dist < hub_distance) {
      hub_distance = dist;
      hub = {c, p};
    }
  }
  return hub;
}

void add_hub_candidate(HubCandidates& hubs, int hub, std::size_t shell, double parent_share) {
  if (parent_share >= kHubLow && parent_share <= 1 - kHubLow)
    hubs[hub].push_back({shell, parent_share});
}

void decide_hubs(const HubCandidates& hubs, const rigid_detail::Neighbours& chain,
                 std::vector<Decision>& decisions) {
  for (const auto& [c, list] : hubs) decide_hub(c, chain.previous(c), list, decisions);
}

}  // namespace autorig::bone_fit

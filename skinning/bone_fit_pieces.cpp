// Steps 4 and 5 of bone_fit: pieces that sit in a larger piece, by how the shells' boxes hold one
// another.
//
// Step 4, fastened pieces: a fit that is a near tie between two bones (second distance within 15%
// of the first: a jaw between the neck's bone and the head's, an ear beside the top of the head, a
// bolt on a plate near the next bone) follows the larger piece whose box holds most of its own (at
// least a quarter), when that piece goes to one of the two joints and is itself sure.
//
// Step 5, nested pieces: an eye disc in its socket is concentric with it and equally far from
// every bone; what tells it apart is that it sits inside a larger piece of the same joint and holds
// no piece itself. Such an innermost piece goes to a side joint of that joint (an eye or look-at
// joint) that would otherwise move nothing, when the side joint is nearer to it than its joint's
// bone.
#include <algorithm>
#include <limits>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit {
namespace {

constexpr double kFastenTie = 1.15;     // a fit this close to a tie (d2/d1) may follow its holder
constexpr double kFastenInside = 0.25;  // share of a piece's box inside the larger piece's box
constexpr double kFastenLarger = 1.5;   // the larger piece's box diagonal, in the piece's

std::vector<int> joints_of(const std::vector<Decision>& decisions) {
  std::vector<int> joints(decisions.size());
  for (std::size_t s = 0; s < decisions.size(); ++s) joints[s] = decisions[s].joint;
  return joints;
}

// A near-tie fit that may follow what it is fastened to.
bool near_tie(const Decision& d) {
  return d.kind == Kind::fit && d.second >= 0 && d.scores.size() >= 2 &&
         d.scores[1] <= kFastenTie * d.scores[0];
}

struct Holder {
  std::size_t shell;  // boxes.size() for none
  double inside = 0;  // the share of the piece's box inside the holder's
};

// The larger, sure piece of the fit's two joints that holds most of shell s's box; between equal
// holds, the one on the fit's own joint, then the lower shell.
Holder find_holder(const PieceBoxes& boxes, std::size_t s, const Decision& d,
                   const std::vector<int>& joint_before,
                   const std::vector<double>& confidence_before, double review_threshold) {
  const std::size_t none = joint_before.size();
  Holder best{none};
  for (std::size_t t : boxes.meeting(s)) {
    if ((joint_before[t] != d.second && joint_before[t] != d.joint) ||
        confidence_before[t] < review_threshold)
      continue;
    if (boxes.diagonal(t) < kFastenLarger * boxes.diagonal(s)) continue;
    const double inside = boxes.share_inside(s, t);
    const bool own = joint_before[t] == d.joint;
    const bool best_own = best.shell < none && joint_before[best.shell] == d.joint;
    if (inside > best.inside ||
        (inside == best.inside && (own > best_own || (own == best_own && t < best.shell))))
      best = {t, inside};
  }
  return best;
}

void fasten_to(const Holder& holder, int holder_joint, Decision& d) {
  if (holder_joint != d.joint) {
    std::swap(d.joint, d.second);
    std::swap(d.order[0], d.order[1]);
    std::swap(d.scores[0], d.scores[1]);
  }
  d.kind = Kind::fastened;
  d.fastened_to = static_cast<int>(holder.shell);
  d.share = holder.inside;
  d.confidence = confidence::fastened(d.confidence);
}

// The side joints that may take a shell but move nothing yet.
std::vector<int> idle_side_joints(const Skeleton& skeleton, const BoneModel& bones,
                                  const std::vector<char>& moves) {
  std::vector<int> idle;
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (bones.candidate[j] && bones.side_leaf[j] && !moves[j] && skeleton[j].parent >= 0)
      idle.push_back(static_cast<int>(j));
  return idle;
}

// The lowest larger shell of `joint` whose box holds shell s's, when s holds no smaller shell
// itself; -1 otherwise.
int nest_of(const PieceBoxes& boxes, std::size_t s, int joint,
            const std::vector<int>& joint_before) {
  int container = -1;
  bool innermost = true;
  for (std::size_t t : boxes.meeting(s)) {
    if (joint_before[t] == joint && boxes.diagonal(t) > boxes.diagonal(s) && boxes.within(s, t) &&
        (container < 0 || static_cast<int>(t) < container))
      container = static_cast<int>(t);
    if (boxes.diagonal(t) < boxes.diagonal(s) && boxes.within(t, s)) innermost = false;
  }
  return innermost ? container : -1;
}

struct IdleJoint {
  int joint = -1;
  double distance = std::numeric_limits<double>::infinity();
};

// The idle side joint of `joint` nearest to `centre`, when it is nearer than the joint's bone.
IdleJoint nearest_idle_child(const Skeleton& skeleton, const BoneModel& bones,
                             const std::vector<int>& idle, int joint, const Vec3& centre) {
  const double bone = bone_distance(bones, joint, centre);
  IdleJoint pick;
  for (int l : idle) {
    if (skeleton[l].parent != joint) continue;
    const double dl = (centre - skeleton[l].position).norm();
    if (dl < bone && dl < pick.distance) pick = {l, dl};
  }
  return pick;
}

}  // namespace

PieceBoxes::PieceBoxes(std::vector<Box> boxes, double model_size)
    : tolerance_(1e-9 * std::max(model_size, 1e-300)), grid_(std::move(boxes), tolerance_) {}

double PieceBoxes::share_inside(std::size_t a, std::size_t b) const {
  const Box &ba = box(a), &bb = box(b);
  double share = 1;
  for (int k = 0; k < 3; ++k) {
    const double extent = ba.hi[k] - ba.lo[k];
    const double overlap = std::min(ba.hi[k], bb.hi[k]) - std::max(ba.lo[k], bb.lo[k]);
    if (overlap < -tolerance_) return 0.0;
    share *= extent > tolerance_ ? std::max(0.0, overlap) / extent : 1.0;
  }
  return share;
}

bool PieceBoxes::within(std::size_t a, std::size_t b) const {
  return (box(a).lo.array() >= box(b).lo.array() - tolerance_).all() &&
         (box(a).hi.array() <= box(b).hi.array() + tolerance_).all();
}

void fasten_pieces(const PieceBoxes& boxes, double review_threshold,
                   std::vector<Decision>& decisions) {
  const std::vector<int> joint_before = joints_of(decisions);
  std::vector<double> confidence_before(decisions.size());
  for (std::size_t s = 0; s < decisions.size(); ++s) confidence_before[s] = decisions[s].confidence;
  for (std::size_t s = 0; s < decisions.size(); ++s) {
    Decision& d = decisions[s];
    if (!near_tie(d)) continue;
    const Holder holder =
        find_holder(boxes, s, d, joint_before, confidence_before, review_threshold);
    if (holder.shell == decisions.size() || holder.inside < kFastenInside) continue;
    fasten_to(holder, joint_before[holder.shell], d);
  }
}

void nest_pieces(const Skeleton& skeleton, const BoneModel& bones, const PieceBoxes& boxes,
                 const std::vector<Vec3>& centres, const std::vector<char>& moves,
                 std::vector<Decision>& decisions) {
  const std::vector<int> idle = idle_side_joints(skeleton, bones, moves);
  if (idle.empty()) return;
  const std::vector<int> joint_before = joints_of(decisions);
  for (std::size_t s = 0; s < decisions.size(); ++s) {
    Decision& d = decisions[s];
    if (d.kind != Kind::fit && d.kind != Kind::side) continue;
    if (std::none_of(idle.begin(), idle.end(),
                     [&](int l) { return skeleton[l].parent == d.joint; }))
      continue;
    const int container = nest_of(boxes, s, d.joint, joint_before);
    if (container < 0) continue;
    const IdleJoint pick = nearest_idle_child(skeleton, bones, idle, d.joint, centres[s]);
    if (pick.joint < 0) continue;
    d.second = d.joint;
    d.joint = pick.joint;
    d.kind = Kind::nested;
    d.fastened_to = container;
    d.confidence = confidence::nested();
    d.order.insert(d.order.begin(), pick.joint);
    d.scores.insert(d.scores.begin(), pick.distance);
  }
}

void mark_moving_joints(const std::vector<Decision>& decisions, std::vector<char>& moves) {
  for (const Decision& d : decisions) moves[d.joint] = 1;
}

}  // namespace autorig::bone_fit

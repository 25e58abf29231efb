// The questions of bone_fit: shells whose joint the geometry cannot settle get their confidence
// capped (bone_fit_confidence.cpp), so they are flagged at the default threshold.
//   - A piece that bridges two larger pieces of different joints (step 6: its box reaching into
//     each, at places apart: a collar between body and head, a tube between two housings) may be
//     fastened to either.
//   - A piece given to a branching root (a hips joint): whether the root carries the pelvis is the
//     rig's convention.
//   - A piece whose nearer side joint was passed over, when that joint moves nothing: it may have
//     been meant for it.
#include <limits>

#include "skinning/bone_fit.h"

namespace autorig::bone_fit {
namespace {

constexpr double kBridgeInside = 0.1;  // share of a piece's box inside each of two larger pieces

// A larger piece that shell s reaches into.
struct Met {
  int joint;
  double share;  // of s's box inside it
  Vec3 lo, hi;   // the overlap of the two boxes
};

std::vector<Met> larger_pieces_met(const PieceBoxes& boxes, std::size_t s,
                                   const std::vector<Decision>& decisions) {
  std::vector<Met> met;
  for (std::size_t t : boxes.meeting(s)) {
    if (boxes.diagonal(t) < boxes.diagonal(s)) continue;
    const double share = boxes.share_inside(s, t);
    if (share < kBridgeInside) continue;
    met.push_back({decisions[t].joint, share, boxes.box(s).lo.cwiseMax(boxes.box(t).lo),
                   boxes.box(s).hi.cwiseMin(boxes.box(t).hi)});
  }
  return met;
}

// Whether the two overlaps are disjoint along some axis (a piece leaning on two neighbours at one
// place does not bridge them).
bool apart(const Met& x, const Met& y, double tolerance) {
  bool out = false;
  for (int k = 0; k < 3; ++k) out |= x.hi[k] < y.lo[k] - tolerance || y.hi[k] < x.lo[k] - tolerance;
  return out;
}

// The joint, other than `joint`, of the bridged piece that holds most of the shell (the lower
// joint on a tie); -1 when the shell bridges nothing.
int bridged_joint(const std::vector<Met>& met, int joint, double tolerance) {
  int other = -1;
  double other_share = -1;
  for (std::size_t x = 0; x < met.size(); ++x)
    for (std::size_t y = x + 1; y < met.size(); ++y) {
      if (met[x].joint == met[y].joint || !apart(met[x], met[y], tolerance)) continue;
      for (const Met* m : {&met[x], &met[y]})
        if (m->joint != joint &&
            (m->share > other_share || (m->share == other_share && m->joint < other))) {
          other = m->joint;
          other_share = m->share;
        }
    }
  return other;
}

}  // namespace

void cap_branching_roots(const BoneModel& bones, std::vector<Decision>& decisions) {
  for (Decision& d : decisions)
    if (bones.branching_root[d.joint] && d.second >= 0) {
      d.confidence = confidence::branching_root_cap(d.confidence);
      d.root_capped = true;
    }
}

void cap_passed_over_side_joints(const std::vector<char>& moves, std::vector<Decision>& decisions) {
  for (Decision& d : decisions)
    if (d.kind == Kind::side && !moves[d.passed_over])
      d.confidence = confidence::passed_over_cap(d.confidence);
}

void question_bridges(const Skeleton& skeleton, const BoneModel& bones, const PieceBoxes& boxes,
                      const std::vector<Vec3>& centres, std::vector<Decision>& decisions) {
  for (std::size_t s = 0; s < decisions.size(); ++s) {
    Decision& d = decisions[s];
    // A hub is decided by its two sides already (step 3), and a fastened piece by its container.
    if (d.kind != Kind::fit && d.kind != Kind::side) continue;
    const int other =
        bridged_joint(larger_pieces_met(boxes, s, decisions), d.joint, boxes.tolerance());
    if (other < 0) continue;
    d.bridge = other;
    d.bridge_score = bone_distance(bones, other, centres[s]);
    if (!(d.bridge_score < std::numeric_limits<double>::infinity()))
      d.bridge_score = (centres[s] - skeleton[other].position).norm();
    d.confidence = confidence::bridge_cap(d.confidence);
  }
}

}  // namespace autorig::bone_fit

// bone_rank, the strategy the default (auto) runs on an imported skeleton: a model fitted on the
// corpus ranks the few joints whose bones lie nearest each shell, by geometric features of the
// shell against each bone (rank_features.h: distances, which side of the joint the surface lies
// on, what kind of joint it is, the piece it sits in), and gives the probability that the winner
// moves the shell the way an artist's weights would (bone_rank_model.h). The confidence is that
// probability, calibrated on the corpus. A ball centred on a joint moves the same on the joint and
// on its parent: such a shell is reported as equivalent, and goes to the side the rig convention
// names (RigidOptions::ball_side). docs/rigid-skinning.md gives the features, the fit and the
// cross-validated figures.
#include <algorithm>

#include <fmt/format.h>

#include "skinning/bone_rank_model.h"
#include "skinning/parallel.h"
#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"

namespace autorig {
namespace {

using bone_rank::Probabilities;
using bone_rank::ShellCandidates;

// A surface within this share of its size of a sphere about a joint turns about it in place: the
// referee's tolerance is 2% of the box diagonal, the surface's distance to itself after turning
// at most twice this.
constexpr double kSphereTolerance = 0.01;

// The candidate (other than `best`) that moves the shell as `best` does: its parent or child, with
// the shell a ball about the child. -1 for none.
int equivalent_candidate(const Skeleton& skeleton, const ShellCandidates& c, std::size_t best) {
  const int j = c.joints[best];
  for (std::size_t k = 0; k < c.joints.size(); ++k) {
    if (k == best) continue;
    const int m = c.joints[k];
    if (skeleton[m].parent == j && c.sphere_error[k] <= kSphereTolerance)
      return static_cast<int>(k);
    if (skeleton[j].parent == m && c.sphere_error[best] <= kSphereTolerance)
      return static_cast<int>(k);
  }
  return -1;
}

std::string joint_label(const Skeleton& skeleton, int j) {
  return skeleton[j].id.empty() ? fmt::format("joint {}", j) : skeleton[j].id;
}

// Candidate indices by probability, most probable first (the nearer bone first on a tie).
std::vector<std::size_t> by_probability(const Probabilities& p) {
  std::vector<std::size_t> order(p.candidate.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return p.candidate[x] > p.candidate[y]; });
  return order;
}

std::string fit_reason(const Skeleton& skeleton, const ShellCandidates& c, const Probabilities& p,
                       const std::vector<std::size_t>& order) {
  std::string r = fmt::format("the bone of {} explains it best (probability {:.2f}",
                              joint_label(skeleton, c.joints[order[0]]), p.candidate[order[0]]);
  if (order.size() > 1)
    r += fmt::format("; next {} {:.2f}", joint_label(skeleton, c.joints[order[1]]),
                     p.candidate[order[1]]);
  r += ")";
  if (p.none >= 0.2) r += fmt::format("; {:.2f} that no one joint moves it as drawn", p.none);
  return r;
}

}  // namespace

namespace bone_rank {

ShellAssignment decide(const Skeleton& skeleton, const ShellCandidates& c,
                       const Parameters& parameters, const RigidOptions& options) {
  const Probabilities p = probabilities(c, parameters);
  std::vector<std::size_t> order = by_probability(p);
  double probability = p.candidate[order[0]];
  std::string reason;
  const int mate = equivalent_candidate(skeleton, c, order[0]);
  if (mate >= 0) {
    const std::size_t m = static_cast<std::size_t>(mate);
    const bool mate_is_child = skeleton[c.joints[m]].parent == c.joints[order[0]];
    const std::size_t child = mate_is_child ? m : order[0], parent = mate_is_child ? order[0] : m;
    const bool to_child = options.ball_side == BallSide::child;
    probability += p.candidate[m];
    order.erase(std::find(order.begin(), order.end(), m));
    order.erase(order.begin());
    order.insert(order.begin(), {to_child ? child : parent, to_child ? parent : child});
    reason = fmt::format(
        "a ball centred on {}: {} and {} move it the same (equivalent); given to the {} by the "
        "rig's convention",
        joint_label(skeleton, c.joints[child]), joint_label(skeleton, c.joints[parent]),
        joint_label(skeleton, c.joints[child]), to_child ? "child" : "parent");
  } else {
    reason = fit_reason(skeleton, c, p, order);
  }
  ShellAssignment a;
  a.joint = c.joints[order[0]];
  a.confidence = calibrated(std::min(probability, 1.0), parameters);
  a.equivalent = mate >= 0;
  a.blended = p.none;
  for (std::size_t k : order) {
    a.candidates.push_back(c.joints[k]);
    a.candidate_scores.push_back(c.mean_distances[k]);
  }
  a.reason = std::move(reason);
  return a;
}

}  // namespace bone_rank

std::vector<ShellAssignment> rigid_bone_rank(const RigidInput& input, const RigidOptions& options) {
  if (input.skeleton.size() == 0) return rigid_detail::no_joints(input.shells.count(), options);
  std::vector<ShellAssignment> out(input.shells.count());
  const std::vector<ShellCandidates> shells = bone_rank::shell_candidates(input);
  const bone_rank::Parameters& parameters = bone_rank::shipped_parameters();
  parallel_ranges(out.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s)
      out[s] = bone_rank::decide(input.skeleton, shells[s], parameters, options);
  });
  rigid_detail::apply_threshold(out, options);
  return out;
}

}  // namespace autorig

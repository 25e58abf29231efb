// nearest_center: the seed's first idea, kept for comparison. The shell's centre is the mean of
// its vertex positions (every member vertex, as the referee takes it); the shell goes to the joint
// closest to that centre. Confidence: 1 - d1/d2 of the two closest joints.
#include <fmt/format.h>

#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"

namespace autorig {

std::vector<ShellAssignment> rigid_nearest_center(const RigidInput& input,
                                                  const RigidOptions& options) {
  using namespace rigid_detail;
  std::vector<ShellAssignment> out(input.shells.count());
  for (std::size_t s = 0; s < out.size(); ++s) {
    const Vec3 centre = shell_mean(input.mesh, input.shells, s);
    const NearestTwo near = nearest_two(input.skeleton, centre);
    ShellAssignment& a = out[s];
    a.joint = near.first;
    if (near.first < 0) {
      a.confidence = 0;
      a.reason = "the skeleton has no joints";
      continue;
    }
    a.candidates.push_back(near.first);
    a.candidate_scores.push_back(near.first_distance);
    if (near.second >= 0) {
      a.candidates.push_back(near.second);
      a.candidate_scores.push_back(near.second_distance);
      a.confidence = distance_margin(near.first_distance, near.second_distance);
    }
    a.reason = fmt::format("the joint closest to the shell's centre ({} away",
                           short_number(near.first_distance));
    if (near.second >= 0)
      a.reason += fmt::format("; next is {} at {}", input.skeleton[near.second].id,
                              short_number(near.second_distance));
    a.reason += ")";
  }
  apply_threshold(out, options);
  return out;
}

}  // namespace autorig

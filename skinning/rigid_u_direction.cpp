// u_direction: the seed method, exactly (docs/rigid-skinning.md), with the referee's choices
// where a neighbour is missing:
//   1. the centre is the mean of the shell's vertex positions;
//   2. j = the joint closest to the centre; a = previous(j), b = next(j) along j's chain;
//      - where next(j) == j but j has children in the skeleton (a branch: an imported skeleton's
//        chains end at every branch), b = the child closest to the centre;
//      - a missing neighbour is j itself (a chain's first joint at the rig's root, a leaf);
//      - if a == b there is no direction: the shell keeps j;
//   3. U = 0 at a and 1 at b; the shell's vertex of lowest U (the first one on a tie);
//   4. the shell goes to the joint closest to that vertex.
// Confidence: 1 - d1/d2 of the two joints closest to that vertex.
#include <limits>

#include <fmt/format.h>

#include "skinning/rigid.h"
#include "skinning/rigid_detail.h"

namespace autorig {

namespace {

// The candidates (`first`, then the runner-up) and the confidence of a choice by distance alone.
void take_nearest_two(ShellAssignment& a, int first, const rigid_detail::NearestTwo& near) {
  a.candidates = {first};
  a.candidate_scores = {near.first_distance};
  if (near.second >= 0) {
    a.candidates.push_back(near.second);
    a.candidate_scores.push_back(near.second_distance);
  }
  a.confidence = rigid_detail::distance_margin(near.first_distance, near.second_distance);
}

}  // namespace

std::vector<ShellAssignment> rigid_u_direction(const RigidInput& input,
                                               const RigidOptions& options) {
  using namespace rigid_detail;
  const Skeleton& skeleton = input.skeleton;
  const Neighbours chain(skeleton, input.chains);
  std::vector<ShellAssignment> out(input.shells.count());
  for (std::size_t s = 0; s < out.size(); ++s) {
    ShellAssignment& a = out[s];
    const Vec3 centre = shell_mean(input.mesh, input.shells, s);
    const int j = nearest_joint(skeleton, centre);
    if (j < 0) {
      a.confidence = 0;
      a.reason = "the skeleton has no joints";
      continue;
    }
    const int prev = chain.previous(j);
    int next = chain.next(j);
    if (next == j && !chain.children(j).empty()) {
      double best = std::numeric_limits<double>::infinity();
      for (int c : chain.children(j)) {
        const double d = (skeleton[c].position - centre).squaredNorm();
        if (d < best) {
          best = d;
          next = c;
        }
      }
    }
    const std::string& name = skeleton[j].id;
    if (prev == next) {
      a.joint = j;
      take_nearest_two(a, j, nearest_two(skeleton, centre));
      a.reason =
          fmt::format("{} is the joint closest to the centre and has no chain direction", name);
      continue;
    }
    const Vec3 pa = skeleton[prev].position;
    const Vec3 axis = skeleton[next].position - pa;
    const double axis2 = axis.squaredNorm();
    std::uint32_t low = input.shells.members[input.shells.start[s]];
    double low_u = std::numeric_limits<double>::infinity();
    for (std::uint32_t k = input.shells.start[s]; k < input.shells.start[s + 1]; ++k) {
      const std::uint32_t v = input.shells.members[k];
      const double u = (position(input.mesh, v) - pa).dot(axis) / axis2;
      if (u < low_u) {
        low_u = u;
        low = v;
      }
    }
    const NearestTwo near = nearest_two(skeleton, position(input.mesh, low));
    a.joint = near.first;
    take_nearest_two(a, near.first, near);
    a.reason =
        fmt::format("the joint closest to the shell's lowest vertex along {} -> {} (vertex {})",
                    skeleton[prev].id, skeleton[next].id, low);
  }
  apply_threshold(out, options);
  return out;
}

}  // namespace autorig

// What the bone_rank strategy (rigid_bone_rank.cpp) knows of each shell and each joint that could
// take it: a few candidate joints per shell and, for each, a vector of scale-free geometric
// features; and a few features of the shell itself, which score the choice that no candidate is
// right (a piece the artist blended, which should be flagged). The same function feeds the
// strategy and the program that fits its parameters (tools/fit_bone_rank.cpp), so the two can
// never disagree about what a feature means. docs/rigid-skinning.md describes every feature.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "skinning/rigid.h"

namespace autorig::bone_rank {

// Candidate features. Distances are area-weighted means over the shell's surface samples and are
// divided by the shell's size (its box diagonal), so a feature means the same on any model.
enum CandidateFeature : std::size_t {
  log_distance_ratio,  // log of the mean distance to this joint's bone over the best candidate's
  distance,            // mean distance to the bone / shell size (capped at 4)
  nearest_share,       // the share of the surface nearer this bone than any other candidate's
  behind_share,        // the share whose nearest point of the bone is its start, behind the joint
  beyond_share,        // the share past the end of a bone that ends at another joint
  leaf_share,          // the share along a leaf's extension (a joint with no child)
  point_distance,      // mean distance to the joint's position / shell size (capped at 4)
  log_point_ratio,     // log of that over the least of it among the candidates
  joint_inside,        // the joint lies inside the shell's box
  child_inside,        // a joint its bone reaches lies inside the shell's box
  is_leaf,             // no child
  is_branching,        // two or more children
  is_root,             // no parent
  not_bone_taker,      // bone_fit's model gives it no bone of its own (an end marker, a side leaf)
  parent_of_best,      // the parent of the nearest candidate by bone distance
  child_of_best,       // a child of it
  log_bone_length,     // log of its longest bone / shell size (clamped to -3 .. 3)
  is_best,             // the nearest by bone distance
  shares_place,        // another joint stands at the same place (a fan of finger roots, an IK copy)
  log_subtree,         // log of the joints in its subtree (itself included) over all joints
  container_best,      // the nearest joint of the larger piece this one sits in, if any
  kCandidateFeatures
};

// Shell features, which score "no candidate": how clearly the best bone wins, and the shell's size.
enum ShellFeature : std::size_t {
  bias,
  best_margin,    // log(second mean distance / best), capped at 3
  best_share,     // nearest_share of the best candidate
  best_distance,  // the best candidate's distance feature
  log_size,       // log of shell size / model size
  joints_inside,  // log(1 + the joints that may take a shell inside the shell's box)
  second_share,   // nearest_share of the second candidate
  split_bones,    // how many candidates are nearest to a fifth of the surface or more
  kShellFeatures
};

std::string_view candidate_feature_name(std::size_t f);
std::string_view shell_feature_name(std::size_t f);

constexpr std::size_t kMaxCandidates = 6;

struct ShellCandidates {
  std::vector<int> joints;             // best first by mean bone distance, at most kMaxCandidates
  std::vector<double> mean_distances;  // their mean distances to the bone, in model units
  std::vector<std::array<double, kCandidateFeatures>> features;  // one per candidate
  std::array<double, kShellFeatures> shell{};
  // Per candidate: how far the surface is from a sphere centred on the joint, the largest
  // |distance from the joint - mean distance| / size. Near 0, turning about the joint leaves the
  // surface where it was, so the joint and its parent move it the same.
  std::vector<double> sphere_error;
  double size = 0;  // the shell's box diagonal
};

// Every shell's candidates (the deforming joints; all joints where none deforms) and features.
std::vector<ShellCandidates> shell_candidates(const RigidInput& input);

}  // namespace autorig::bone_rank

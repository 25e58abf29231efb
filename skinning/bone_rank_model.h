// The model of bone_rank: a score per candidate joint from its features (rank_features.h) and one
// for "no candidate is right" from the shell's features, each a sum of small regression trees
// (gradient boosting), turned into probabilities by a softmax over the shell's candidates and
// "none"; and a calibration that turns the winner's
// probability into a confidence that means what it says. The shipped parameters are fitted offline
// on the corpus by tools/fit_bone_rank.cpp, which writes bone_rank_parameters.inc; CI refits them
// and checks that they match.
#pragma once

#include <array>
#include <vector>

#include "skinning/rank_features.h"
#include "skinning/rigid.h"

namespace autorig::bone_rank {

// One node of a regression tree: a split (feature >= 0: go to `left` when the feature is at most
// `threshold`, else to `right`) or a leaf (feature -1) that adds `value` to the score.
struct TreeNode {
  int feature = -1;
  double threshold = 0;
  int left = -1, right = -1;
  double value = 0;
};

// A sum of trees; roots index `nodes`, children index `nodes` too.
struct Forest {
  std::vector<TreeNode> nodes;
  std::vector<int> roots;

  template <std::size_t N>
  double score(const std::array<double, N>& x) const {
    double s = 0;
    for (int r : roots) {
      int n = r;
      while (nodes[n].feature >= 0)
        n = x[static_cast<std::size_t>(nodes[n].feature)] <= nodes[n].threshold ? nodes[n].left
                                                                                : nodes[n].right;
      s += nodes[n].value;
    }
    return s;
  }
};

struct Parameters {
  Forest candidate;  // over CandidateFeature
  Forest none;       // over ShellFeature
  // confidence = sigmoid(scale * logit(p) + offset), p the winner's probability.
  double calibration_scale = 1, calibration_offset = 0;
};

// The parameters fitted on the corpus (bone_rank_parameters.inc).
const Parameters& shipped_parameters();

struct Probabilities {
  std::vector<double> candidate;  // one per candidate of the shell
  double none = 0;                // that no candidate moves the shell right
};
Probabilities probabilities(const ShellCandidates& shell, const Parameters& parameters);

// The calibrated confidence of a winner with probability p.
double calibrated(double p, const Parameters& parameters);

// One shell's assignment (rigid_bone_rank.cpp): the most probable candidate, or for a ball centred
// on a joint the side `options.ball_side` names, with the two probabilities added; the confidence
// is the calibrated probability; flagged is left for the caller.
ShellAssignment decide(const Skeleton& skeleton, const ShellCandidates& shell,
                       const Parameters& parameters, const RigidOptions& options);

}  // namespace autorig::bone_rank

// Scoring a rigid assignment against a file's own weights, with the referee's definitions: a
// shell's truth is the joint with the largest summed weight over its vertices; its share of the
// shell's total weight is its rigidity; a shell is rigid at a rigidity of 0.95 or more. A shell
// moves right when, posed, it stays where the file's weights put it (deform_check.h). Vertices
// without truth (weights that are not finite numbers in the file, SkinnedFile::not_finite_weights)
// are left out; a shell made only of such vertices is left out of the scoring.
#pragma once

#include <vector>

#include "skinning/deform_check.h"
#include "skinning/rigid.h"
#include "skinning/weights.h"

namespace autorig {

struct ShellTruth {
  int joint = -1;  // -1 for a shell without truth
  double rigidity = 0;
  std::size_t left_out = 0;  // its vertices without truth
  bool known = true;         // false when none of its vertices has truth: not scored
};

// `no_truth`: the vertices, ascending, that have no truth (their answer-key lists are empty).
std::vector<ShellTruth> shell_truth(const Shells& shells, const Weights& answer_key,
                                    std::size_t joint_count,
                                    const std::vector<std::uint32_t>& no_truth = {});

struct EvalSummary {
  std::size_t shells = 0;    // the shells scored (with truth)
  std::size_t unscored = 0;  // shells without truth, left out of every other count
  std::size_t rigid = 0, correct = 0, rigid_correct = 0, flagged = 0;
  std::size_t moves_right = 0, rigid_moves_right = 0;
  std::size_t wrong_unflagged = 0;  // shells that do not move right and are not flagged
};

// Whether each shell moves right: its deformation error (shell_deform_errors, deform_check.h) at
// most `tolerance`.
std::vector<char> moves_right(const std::vector<double>& deform_error,
                              double tolerance = DeformOptions{}.tolerance);

// `moves_right` (one per shell): whether it moves like the file's weights; where it is empty, a
// shell moves right when its joint is its truth.
EvalSummary evaluate(const std::vector<ShellTruth>& truth,
                     const std::vector<ShellAssignment>& assigned,
                     const std::vector<char>& moves_right = {});

}  // namespace autorig

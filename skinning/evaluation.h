// Scoring a rigid assignment against a file's own weights, with the referee's definitions: a
// shell's truth is the joint with the largest summed weight over its vertices; its share of the
// shell's total weight is its rigidity; a shell is rigid at a rigidity of 0.95 or more. A shell
// moves right when, posed, it stays where the file's weights put it (deform_check.h).
#pragma once

#include <vector>

#include "skinning/deform_check.h"
#include "skinning/rigid.h"
#include "skinning/weights.h"

namespace autorig {

struct ShellTruth {
  int joint = -1;
  double rigidity = 0;
};

std::vector<ShellTruth> shell_truth(const Shells& shells, const Weights& answer_key,
                                    std::size_t joint_count);

struct EvalSummary {
  std::size_t shells = 0, rigid = 0, correct = 0, rigid_correct = 0, flagged = 0;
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

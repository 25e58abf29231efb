// Scoring a rigid assignment against a file's own weights, with the referee's definitions: a
// shell's truth is the joint with the largest summed weight over its vertices; its share of the
// shell's total weight is its rigidity; a shell is rigid at a rigidity of 0.95 or more.
#pragma once

#include <vector>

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
  std::size_t shells = 0, rigid = 0, correct = 0, rigid_correct = 0, flagged = 0,
              wrong_unflagged = 0;
};

EvalSummary evaluate(const std::vector<ShellTruth>& truth,
                     const std::vector<ShellAssignment>& assigned);

}  // namespace autorig

// Scoring a rigid assignment against a file's own weights, with the referee's definitions: a
// shell's truth is the joint with the largest summed weight over its vertices; its share of the
// shell's total weight is its rigidity; a shell is rigid at a rigidity of 0.95 or more. A shell
// moves right when, posed, it stays where the file's weights put it (deform_check.h). Vertices
// without truth (weights that are not finite numbers in the file, SkinnedFile::not_finite_weights)
// are left out; a shell made only of such vertices is left out of the scoring.
#pragma once

#include <cstddef>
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

// The vertex error (vertex_deform_errors) of one region of the body: the vertices on which the
// file's own weights are strongest on one joint. It says where the skin moves differently, and how
// the two weightings share that region among its joints.
struct RegionError {
  int joint = -1;            // the file's strongest joint on these vertices
  std::size_t vertices = 0;  // with an error (a vertex without truth has none)
  double share = 0;          // of the error summed over every vertex
  double mean = 0, p95 = 0;  // of these vertices' errors
  struct Split {
    int joint;
    double file, fresh;  // the joint's mean weight over the region, in the file and the new weights
  };
  std::vector<Split> splits;  // the joints whose mean weights differ most, largest first
};

// One region per joint that is some vertex's strongest in `answer_key` (ties to the lower joint),
// the largest share of the error first (ties by joint); each with its `splits` joints whose mean
// weights differ most (at most `splits`, differences under 0.005 left out). `errors` has one entry
// per vertex (NaN: no error, not counted).
std::vector<RegionError> vertex_error_by_region(const Weights& answer_key, const Weights& fresh,
                                                const std::vector<double>& errors,
                                                std::size_t splits = 3);

}  // namespace autorig

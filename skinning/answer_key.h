// The answer key of a skinned file (SkinnedFile::answer_key): the file's own weights, normalised
// the one way both skinned readers need. A vertex's weights are given as the file lists them;
// weights at or below 0 are dropped (a negative one counted), a joint named twice has its weights
// added up, and what is left is divided by its sum, so every vertex with a weight sums to 1. A
// vertex with any weight that is not a finite number (NaN, infinity) has no truth at all: its list
// is left empty and the vertex is recorded, apart from the vertices that merely carry no weight.
// Only `eval` reads the key; nothing that re-skins does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "skinning/weights.h"

namespace autorig {

// What the normalisation repaired, for the readers' warnings.
struct AnswerKeyRepairs {
  std::size_t negative = 0;    // negative weights, taken as 0
  std::size_t repeated = 0;    // vertices that name one joint twice
  std::size_t unweighted = 0;  // vertices with no weight above 0 (they get no influence)
  std::size_t not_finite = 0;  // vertices with a weight that is not finite (left without truth)
  std::size_t off_sum = 0;     // vertices whose weights the reader found off 1 (check_sum)
  double worst_sum_error = 0;  // the largest such error
};

class AnswerKey {
 public:
  // Appends to `key`, which must be empty (start gets its leading 0 here).
  AnswerKey(Weights& key, std::size_t joint_count);

  // One weight of the current vertex, in the file's order; `joint` is not read for a weight that
  // is not above 0.
  void add(int joint, float weight);
  // Ends the current vertex: its weights merged by joint and renormalised. Returns the sum they
  // had (in double, in the order given), or 0 for a vertex left without weight (one with a weight
  // that is not finite among them).
  double end_vertex();
  // Counts a vertex whose weights are `error` off 1 when that exceeds `tolerance` (each reader
  // measures the error its own way).
  void check_sum(double error, double tolerance);

  const AnswerKeyRepairs& repairs() const { return repairs_; }
  // The vertices check_sum counted, each with the sum its weights had (end_vertex's).
  const std::vector<std::pair<std::uint32_t, double>>& off_sums() const { return off_sums_; }
  // Per skeleton joint: whether any vertex of the key has a weight on it.
  const std::vector<char>& joint_has_weight() const { return joint_has_weight_; }
  // The vertices, ascending, with a weight that is not finite (their lists are empty), and those
  // with a negative weight (dropped, the rest kept).
  const std::vector<std::uint32_t>& not_finite_vertices() const { return not_finite_; }
  const std::vector<std::uint32_t>& negative_vertices() const { return negative_vertices_; }

 private:
  Weights& key_;
  std::vector<char> joint_has_weight_;
  AnswerKeyRepairs repairs_;
  std::vector<std::pair<std::uint32_t, double>> off_sums_;
  std::vector<std::uint32_t> not_finite_, negative_vertices_;
  double last_sum_ = 0;    // the sum of the vertex end_vertex ended last
  std::size_t first_ = 0;  // the current vertex's first influence in key_.influences
  double sum_ = 0;
  std::size_t negative_ = 0;  // the current vertex's negative weights
  bool repeats_ = false;
  bool not_finite_now_ = false;  // the current vertex has a weight that is not finite
};

}  // namespace autorig

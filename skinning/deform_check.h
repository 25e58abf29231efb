// Does a re-skinned shell move like the artist's? The referee's measure
// (../shared/referee/deform.py, shell_errors), computed the same way: 16 random poses in which
// every joint turns its subtree about its bind position (world axes, composed down the
// hierarchy) by a rotation drawn from the joint's name and the pose number alone (numpy's
// generator, pose_random.h); linear blend skinning with the file's weights and with the new ones;
// per shell, the larger of the two one-sided largest vertex-to-triangle distances over the poses
// (at most 600 sampled vertices a side), over the shell's bind-pose bounding-box diagonal. A shell
// whose weights agree (every vertex's normalised weights within 1e-4) gets 0 without posing. A
// shell moves right when its error is at most 0.02.
// The referee's per-vertex measure for smooth weights (deform.py, vertex_errors) comes from the
// same poses: each vertex's largest distance between the two skinnings over the poses, over the
// model's bind-pose bounding-box diagonal; `referee.py deform` prints its mean and 95th percentile.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "framework/math.h"
#include "framework/skeleton.h"
#include "skinning/gltf_io.h"
#include "skinning/mesh.h"
#include "skinning/shells.h"
#include "skinning/weights.h"

namespace autorig {

struct DeformOptions {
  int poses = 16;
  double max_degrees = 45;
  std::size_t max_points = 600;  // sampled vertices a side, at most
  double same_weights = 1e-4;    // weights closer than this on every vertex are the same
  double tolerance = 0.02;       // the error at which a shell still moves right
};

// What the poses are drawn from: per joint, the name its rotation is drawn from, its parent (-1
// for a root; parents need not come first) and its bind position, the pivot it turns about.
struct PoseRig {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Vec3> pivots;
};
PoseRig pose_rig(const Skeleton& skeleton);

// One joint's skinning matrix in a pose: p goes to linear * p + translation.
struct PoseMatrix {
  Mat3 linear = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
};

// The rotation of joint `name` in pose `pose`: the axis from three normal draws, the angle a
// uniform draw in [0, max_degrees) degrees, from np.random.default_rng([crc32(name), pose]).
Mat3 pose_rotation(const std::string& name, int pose, double max_degrees);
// Every joint's skinning matrix in pose `pose`.
std::vector<PoseMatrix> pose_matrices(const PoseRig& rig, int pose, double max_degrees);

// The two skinnings to compare. `truth_sums` lists the vertices of `truth` whose weights, as the
// file stores them, sum to other than 1, with that sum: the referee skins with the stored weights,
// so those vertices are scaled by it (SkinnedFile::answer_key_sums). `no_truth`, when given, lists
// (ascending) the vertices `truth` has nothing for (SkinnedFile::not_finite_weights): they are left
// out of their shell's comparison, as points and as corners of triangles (the referee, which skins
// them with NaN, has no answer for them). A shell left with nothing to compare gets 0.
// `fresh_sums`, when given, does for `fresh` what `truth_sums` does for `truth`: new weights read
// back from a re-skinned file (reskinned_weights) are skinned as that file stores them.
struct DeformPair {
  const Weights& truth;
  const std::vector<std::pair<std::uint32_t, double>>& truth_sums;
  const Weights& fresh;
  const std::vector<std::uint32_t>* no_truth = nullptr;
  const std::vector<std::pair<std::uint32_t, double>>* fresh_sums = nullptr;
};

// Per shell (indexed as `shells`), the error. `referee_order` lists the shells in the referee's
// numbering (referee_shell_order), the order in which its one sampler (seed 7) picks vertices.
std::vector<double> shell_deform_errors(const Mesh& mesh, const Shells& shells,
                                        const std::vector<std::uint32_t>& referee_order,
                                        const PoseRig& rig, const DeformPair& weights,
                                        const DeformOptions& options = {});

// The same for a skinned file and new weights for its mesh: its skeleton, its answer key.
std::vector<double> shell_deform_errors(const SkinnedFile& file, const Shells& shells,
                                        const Weights& fresh, const DeformOptions& options = {});

// Per vertex of the mesh, the referee's vertex error (deform.py, vertex_errors): the largest
// distance between the vertex skinned with `truth` and with `fresh` over the poses, divided by the
// bind-pose bounding-box diagonal of every vertex of the mesh (1 when that is 0). Every vertex
// counts, those no face uses too, as the referee's do. A vertex with no weight on a side is skinned
// to the origin on that side, as the referee's linear blend skinning does; a vertex of `no_truth`
// gets NaN, as the referee's (it skins NaN weights), and the summary leaves it out.
std::vector<double> vertex_deform_errors(const Mesh& mesh, const PoseRig& rig,
                                         const DeformPair& weights,
                                         const DeformOptions& options = {});
// The same for a skinned file and new weights for its mesh: its skeleton, its answer key.
std::vector<double> vertex_deform_errors(const SkinnedFile& file, const Weights& fresh,
                                         const DeformOptions& options = {});

// What `referee.py deform` prints of the vertex errors: their mean and 95th percentile (numpy's
// default, linear interpolation between the two nearest ranks), over the vertices that have an
// error (NaN ones are left out and counted; the referee would print nan). Both are NaN when no
// vertex has an error.
struct VertexErrorSummary {
  double mean = 0, p95 = 0;
  std::size_t vertices = 0;  // the vertices counted
  std::size_t left_out = 0;  // the vertices without an error (no truth)
};
VertexErrorSummary summarize_vertex_errors(const std::vector<double>& errors);

// np.percentile(values, q) with its default (linear) method: the value at rank (n - 1) q / 100 of
// the sorted values, between the two nearest ranks as numpy's _lerp takes it. NaN when empty.
double numpy_percentile(std::vector<double> values, double q);

// The weights of a re-skinned copy of `original`, read back, as the referee takes them: by
// original joint, matched by name, and with the sums `copy` stores them with (for
// DeformPair::fresh_sums); `not_finite`, the copy's vertices whose weights are not finite numbers
// (the referee gives them NaN: add them to no_truth). Throws Error, as the referee refuses it,
// when the copy's skinned vertices are not as many as the original's or it names a joint the
// original lacks.
struct ReskinnedWeights {
  Weights weights;
  std::vector<std::pair<std::uint32_t, double>> sums;
  std::vector<std::uint32_t> not_finite;
};
ReskinnedWeights reskinned_weights(const SkinnedFile& original, const SkinnedFile& copy);

}  // namespace autorig

// Does a re-skinned shell move like the artist's? The referee's measure
// (../shared/referee/deform.py, shell_errors), computed the same way: 16 random poses in which
// every joint turns its subtree about its bind position (world axes, composed down the
// hierarchy) by a rotation drawn from the joint's name and the pose number alone (numpy's
// generator, pose_random.h); linear blend skinning with the file's weights and with the new ones;
// per shell, the larger of the two one-sided largest vertex-to-triangle distances over the poses
// (at most 600 sampled vertices a side), over the shell's bind-pose bounding-box diagonal. A shell
// whose weights agree (every vertex's normalised weights within 1e-4) gets 0 without posing. A
// shell moves right when its error is at most 0.02.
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
struct DeformPair {
  const Weights& truth;
  const std::vector<std::pair<std::uint32_t, double>>& truth_sums;
  const Weights& fresh;
  const std::vector<std::uint32_t>* no_truth = nullptr;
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

}  // namespace autorig

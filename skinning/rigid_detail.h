// Internal to the rigid strategies (not part of the skinning API): what they share about chains,
// joints and shells.
#pragma once

#include <string>
#include <vector>

#include "framework/math.h"
#include "skinning/rigid.h"

namespace autorig::rigid_detail {

// previous()/next() of every joint: the ChainSet's when it covers the skeleton (rigs built from
// templates, and imported skeletons whose chains come from chains_from_hierarchy), otherwise the
// hierarchy's own (previous = parent, next = the only child); a missing neighbour is the joint
// itself, as in framework/chain.h. Also the children of every joint.
class Neighbours {
 public:
  Neighbours(const Skeleton& skeleton, const ChainSet& chains);
  int previous(int joint) const { return previous_[joint]; }
  int next(int joint) const { return next_[joint]; }
  const std::vector<int>& children(int joint) const { return children_[joint]; }

 private:
  std::vector<int> previous_, next_;
  std::vector<std::vector<int>> children_;
};

inline Vec3 position(const Mesh& mesh, std::uint32_t v) {
  return mesh.positions[v].cast<double>();
}

// The mean of the shell's vertex positions (every member vertex, seam duplicates included, as the
// referee's rules take it).
Vec3 shell_mean(const Mesh& mesh, const Shells& shells, std::size_t shell);

// The joint closest to `p` (the lowest index on a tie); -1 for an empty skeleton.
int nearest_joint(const Skeleton& skeleton, const Vec3& p);
// The nearest joint that moves the mesh (Joint::deform); the nearest of all where none does.
int nearest_deforming_joint(const Skeleton& skeleton, const Vec3& p);
// The two closest joints and their distances (second = -1 when there is one joint).
struct NearestTwo {
  int first = -1, second = -1;
  double first_distance = 0, second_distance = 0;
};
NearestTwo nearest_two(const Skeleton& skeleton, const Vec3& p);

// A confidence for a choice made by distance alone: 1 - d1/d2 (0 when both are equally close).
double distance_margin(double best, double second);

// "12.5" style number for reasons.
std::string short_number(double value);

// Sets flagged from the confidence and the threshold.
void apply_threshold(std::vector<ShellAssignment>& shells, const RigidOptions& options);

// What a strategy gives every shell when the skeleton has no joints: no joint, confidence 0, that
// reason, flagged.
std::vector<ShellAssignment> no_joints(std::size_t shells, const RigidOptions& options);

}  // namespace autorig::rigid_detail

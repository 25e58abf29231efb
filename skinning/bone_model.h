// The bone model of the bone_fit strategy (rigid_bone_fit.cpp): the segments that make up each
// joint's bone, and which joints may take a shell at all. Built once per skeleton; plain data.
//
// Every joint owns segments: to the joints its bone reaches (its chain's next joint; at a branch,
// the children in the joint's aim direction, or all of them when none is), and a leaf (a chain end
// with no children) a segment of its parent bone's length along its aim direction. The aim axis
// is the local axis of the joints' bind orientations that points at their children (Blender's +Y,
// a template's aim axis); it is found from the skeleton itself and used only when most joints
// agree, else the direction from the previous joint stands in.
//
// Not every joint may take a shell: a control joint (Joint::deform false) has no bone; a
// template's chain end (`…_end`) marks where its chain's last bone stops and adds nothing (fingers
// or claws often carry on past it); a leaf at the same place as a joint that carries on (an IK
// target, a chain end on the next chain's first joint) is left out, and so is a leaf at the end of
// its parent's bone where other chains carry on; a leaf that is a side branch of its parent (an
// eye, a pole target) takes only shells that contain it.
#pragma once

#include <limits>
#include <vector>

#include "framework/math.h"
#include "framework/skeleton.h"
#include "skinning/rigid_detail.h"

namespace autorig::bone_fit {

struct Segment {
  int owner;  // the joint whose bone it is
  Vec3 a, b, ab;
  double l2;  // |ab|^2
};

struct BoneModel {
  std::vector<Segment> segments;
  std::vector<std::vector<std::size_t>> segments_of;  // per joint
  std::vector<std::vector<int>> reaches;              // per joint: the joints its bone goes to
  std::vector<char> candidate;                        // per joint: may take a shell
  std::vector<char> side_leaf;       // per joint: a side branch, taking only shells that contain it
  std::vector<char> branching_root;  // a root with several children (a hips or centre of gravity)
  std::vector<double> bone_length;   // the longest segment a joint owns
  int aim = -1;                      // 0..5: +X, -X, +Y, -Y, +Z, -Z of the bind orientation
};

// The signed local axis `aim` (0..5: +X, -X, +Y, -Y, +Z, -Z) of a joint's bind orientation, in
// world space: where its bone points when the rig's joints aim down that axis.
Vec3 aim_direction(const Skeleton& skeleton, int joint, int aim);

// Whether a joint with children, other than j, stands where j does (within 1e-6 of the model
// size): a leaf there only marks where a bone ends.
bool carried_on_elsewhere(const Skeleton& skeleton, const rigid_detail::Neighbours& chain, int j,
                          double model_size);

// The number of joints in each joint's subtree, itself included (parents come first).
std::vector<int> subtree_sizes(const Skeleton& skeleton);

// `model_size` (the diagonal of the mesh's box) scales what counts as one place.
BoneModel build_bone_model(const Skeleton& skeleton, const rigid_detail::Neighbours& chain,
                           double model_size);

inline double segment_distance(const Vec3& p, const Segment& s) {
  if (s.l2 <= 0) return (p - s.a).norm();
  const double t = (p - s.a).dot(s.ab) / s.l2;
  // The ends exactly, so a point beyond a joint is equally far from the two bones meeting there.
  if (t <= 0) return (p - s.a).norm();
  if (t >= 1) return (p - s.b).norm();
  return (p - (s.a + t * s.ab)).norm();
}

// The distance from p to the joint's bone (the nearest of its segments); infinite for a joint
// without one.
inline double bone_distance(const BoneModel& bones, int joint, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t g : bones.segments_of[joint])
    best = std::min(best, segment_distance(p, bones.segments[g]));
  return best;
}

}  // namespace autorig::bone_fit

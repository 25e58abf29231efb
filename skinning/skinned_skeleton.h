// Internal to the skinned-file readers (gltf_read.cpp, fbx_read.cpp): the skeleton of a file whose
// meshes are skinned by one or more skins (glTF skins, FBX skinned meshes), in three steps both
// readers take the same way.
// - align_skins: the first skin's mesh space is the reference; another skin is brought into it
//   through the first of its joints that an already aligned skin shares (skins tried in the order
//   they were aligned), repeated until nothing changes. A skin sharing no joint is left unaligned
//   (its to_ref the identity): each reader says what it does with it.
// - unite_joints: the skins' joints by node, in skin order, each with its bind matrix in the
//   reference space (from the first skin that lists it) and its parent (the nearest ancestor node
//   that is a joint).
// - rig_of_joints: those joints as a Rig (framework/rig_from_joints.h), duplicate names renamed.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "framework/rig_from_joints.h"

namespace autorig::skinned_read_detail {

using Mat4 = Eigen::Matrix4d;

// One skin as the file gives it.
struct SkinBinds {
  std::vector<int> joint_nodes;        // the node of each of its joints, in its order
  std::unordered_map<int, Mat4> bind;  // by node: the joint's bind matrix in the skin's mesh space
  std::string where;                   // the skin's place, for errors
};

struct SkinAlignment {
  std::vector<Mat4> to_ref;   // per skin: its mesh space into the reference space
  std::vector<bool> aligned;  // per skin: whether a shared joint placed it
};
// Throws Error(path, skin.where) when a shared joint's bind matrix is singular.
SkinAlignment align_skins(const std::vector<SkinBinds>& skins, const std::string& path);

struct UnitedJoints {
  std::vector<int> nodes;    // per joint, its node
  std::vector<Mat4> bind;    // per joint, its bind matrix in the reference space
  std::vector<int> parent;   // per joint, its parent joint, -1 for none
  std::vector<int> of_node;  // per node, its joint, -1 for a node that is no joint
};
// `node_parent`: every node's parent node, -1 for a root (a tree: no cycle).
UnitedJoints unite_joints(const std::vector<SkinBinds>& skins, const std::vector<Mat4>& to_ref,
                          const std::vector<int>& node_parent);

// The joints as a rig named `rig_name`, named after their nodes (`node_names`). JointsAsRig's
// input order is the united joints' order.
JointsAsRig rig_of_joints(const UnitedJoints& joints, const std::vector<std::string>& node_names,
                          const std::string& rig_name, const std::string& path);

}  // namespace autorig::skinned_read_detail

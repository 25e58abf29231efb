#include "skinning/skinned_skeleton.h"

#include <algorithm>

#include "skinning/skinned_read_detail.h"

namespace autorig::skinned_read_detail {

SkinAlignment align_skins(const std::vector<SkinBinds>& skins, const std::string& path) {
  SkinAlignment out;
  out.to_ref.assign(skins.size(), Mat4::Identity());
  out.aligned.assign(skins.size(), false);
  if (skins.empty()) return out;
  std::vector<std::size_t> aligned{0};
  out.aligned[0] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < skins.size(); ++s) {
      if (out.aligned[s]) continue;
      for (std::size_t r : std::vector<std::size_t>(aligned)) {
        const std::vector<int>& joints = skins[s].joint_nodes;
        auto shared = std::find_if(joints.begin(), joints.end(),
                                   [&](int n) { return skins[r].bind.count(n) > 0; });
        if (shared == joints.end()) continue;
        out.to_ref[s] = out.to_ref[r] * skins[r].bind.at(*shared) *
                        inverse_or_throw(skins[s].bind.at(*shared), path, skins[s].where);
        aligned.push_back(s);
        out.aligned[s] = true;
        changed = true;
        break;
      }
    }
  }
  return out;
}

UnitedJoints unite_joints(const std::vector<SkinBinds>& skins, const std::vector<Mat4>& to_ref,
                          const std::vector<int>& node_parent) {
  UnitedJoints out;
  out.of_node.assign(node_parent.size(), -1);
  for (std::size_t s = 0; s < skins.size(); ++s)
    for (int n : skins[s].joint_nodes)
      if (out.of_node[n] < 0) {
        out.of_node[n] = static_cast<int>(out.nodes.size());
        out.nodes.push_back(n);
        out.bind.push_back(to_ref[s] * skins[s].bind.at(n));
      }
  out.parent.assign(out.nodes.size(), -1);
  for (std::size_t j = 0; j < out.nodes.size(); ++j) {
    int p = node_parent[out.nodes[j]];
    while (p >= 0 && out.of_node[p] < 0) p = node_parent[p];
    out.parent[j] = p >= 0 ? out.of_node[p] : -1;
  }
  return out;
}

JointsAsRig rig_of_joints(const UnitedJoints& joints, const std::vector<std::string>& node_names,
                          const std::string& rig_name, const std::string& path) {
  std::vector<GivenJoint> given(joints.nodes.size());
  for (std::size_t j = 0; j < given.size(); ++j) {
    given[j].name = node_names[joints.nodes[j]];
    given[j].parent = joints.parent[j];
    given[j].position = joints.bind[j].block<3, 1>(0, 3);
    given[j].orientation = rotation_of(joints.bind[j]);
  }
  return rig_from_joints(given, rig_name, path, DuplicateNames::rename);
}

}  // namespace autorig::skinned_read_detail

#include "framework/rig_from_joints.h"

#include <unordered_set>

#include "framework/chain.h"
#include "framework/error.h"
#include "framework/skeleton.h"

namespace autorig {

namespace {

// The skeleton order, or an Error naming the joints of a cycle by name.
ParentsFirst order_parents_first(const std::vector<GivenJoint>& joints, const std::string& source) {
  std::vector<int> parent(joints.size(), -1);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    parent[j] = joints[j].parent;
    if (parent[j] < -1 || parent[j] >= static_cast<int>(joints.size()))
      throw Error(source, "parents[" + std::to_string(j) + "]",
                  "parent index " + std::to_string(parent[j]) + " is out of range (there are " +
                      std::to_string(joints.size()) + " joints)");
  }
  ParentsFirst sorted = parents_first(parent);
  if (!sorted.cycle.empty()) {
    std::string cycle;
    for (int c : sorted.cycle) cycle += joints[c].name + " -> ";
    throw Error(source, "parents",
                "the parents form a cycle: " + cycle + joints[sorted.cycle.front()].name);
  }
  return sorted;
}

// Hands out unique names in skeleton order: a name already handed out gets the first of _2, _3 ...
// that is neither handed out nor any joint's given name, so a later joint keeps its own.
class UniqueNames {
 public:
  explicit UniqueNames(const std::vector<GivenJoint>& joints) {
    for (const GivenJoint& j : joints) given_.insert(j.name);
  }
  // Returns the name for `name`; `renamed` is set when it differs.
  std::string take(const std::string& name, bool& renamed) {
    std::string unique = name;
    renamed = used_.count(unique) > 0;
    for (int k = 2; used_.count(unique) || (renamed && given_.count(unique)); ++k)
      unique = name + "_" + std::to_string(k);
    used_.insert(unique);
    return unique;
  }

 private:
  std::unordered_set<std::string> given_, used_;
};

}  // namespace

JointsAsRig rig_from_joints(const std::vector<GivenJoint>& joints, const std::string& rig_name,
                            const std::string& source, DuplicateNames duplicates) {
  const ParentsFirst sorted = order_parents_first(joints, source);
  JointsAsRig out;
  out.rig.name = rig_name;
  out.input_of = sorted.order;
  out.skeleton_of = sorted.place;
  UniqueNames names(joints);
  for (int j : sorted.order) {
    const GivenJoint& given = joints[j];
    const std::string where = "joint " + std::to_string(j) + " ('" + given.name + "')";
    Joint joint;
    joint.id = given.name;
    if (duplicates == DuplicateNames::rename) {
      const std::string name = given.name.empty() ? "joint" + std::to_string(j) : given.name;
      bool renamed = false;
      joint.id = names.take(name, renamed);
      if (renamed) out.renamed.push_back({j, name, joint.id});
    }
    joint.parent = given.parent >= 0 ? sorted.place[given.parent] : -1;
    joint.position = given.position;
    joint.orientation = given.orientation;
    joint.deform = given.deform;
    if (!joint.position.allFinite())
      throw Error(source, where, "the position is not finite (NaN or infinity)");
    try {
      out.rig.skeleton.add(std::move(joint));
    } catch (const Error& e) {
      throw Error(source, where, e.message());
    }
  }
  try {
    out.rig.skeleton.validate();
    out.rig.chains = ChainSet(out.rig.skeleton, chains_from_hierarchy(out.rig.skeleton));
  } catch (const Error& e) {
    throw Error(source, e.pointer(), e.message());
  }
  return out;
}

}  // namespace autorig

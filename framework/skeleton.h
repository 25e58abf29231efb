// Skeleton: the computed, flat form of a rig's joints (after ozz's runtime skeleton). Joints are
// stored parents before children, one index per joint, -1 for no parent. Each joint carries its
// bind transform in world space; local transforms are derived from it. The skinning stage and the
// writers compute on this table; the editable side (templates, modules) never reaches them.
#pragma once

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "framework/math.h"

namespace autorig {

struct Joint {
  std::string id;      // unique name
  int parent = -1;     // index into the skeleton, always lower than this joint's own index
  std::string module;  // module name (with side) that made it; empty for imported skeletons
  std::string side;    // "left", "right", "center" or empty
  Vec3 position = Vec3::Zero();         // world-space bind position
  Quat orientation = Quat::Identity();  // world-space bind orientation
  // False for a control joint that moves other joints but never the mesh (a rig's placement root on
  // the ground); skinning gives it no shell.
  bool deform = true;
  // True for a template chain's end marker (finger_L_end, a leg's toe): where its chain's last bone
  // stops. It moves nothing of its own (no joint hangs from it). Set by the builder and when a
  // skeleton file is read (mark_chain_end_markers in chain.h), not written to the file; false in an
  // imported skeleton, where a leaf may be a bone of its own.
  bool chain_end_marker = false;
};

class Skeleton {
 public:
  // Appends a joint; its parent must already be in the table. Returns its index.
  // Throws Error on a duplicate ID or a parent that does not precede it.
  int add(Joint joint);

  std::size_t size() const { return joints_.size(); }
  bool empty() const { return joints_.empty(); }
  const Joint& operator[](std::size_t i) const { return joints_[i]; }
  Joint& operator[](std::size_t i) { return joints_[i]; }
  const std::vector<Joint>& joints() const { return joints_; }

  std::optional<int> find(const std::string& id) const;
  // Like find, but throws Error naming the missing ID.
  int index(const std::string& id) const;

  std::vector<int> children(int joint) const;
  // The bind transform relative to the parent (the world transform for a root joint).
  Transform local(int joint) const;
  Transform world(int joint) const;

  // Checks the invariants: unique non-empty IDs, parents before children (so no cycles), finite
  // transforms. Throws Error describing the first problem found.
  void validate() const;

 private:
  std::vector<Joint> joints_;
  std::unordered_map<std::string, int> by_id_;
};

// Joints given in any order with their parents (`parent[j]`, -1 for a root) put parents first:
// the given order, except that a joint listed before its parent moves to just after it. `order`
// lists the given indices in the new order and `place[j]` is joint j's new index. Where the
// parents form a cycle, `cycle` holds its joints (each the parent of the one before it) and
// `order` and `place` are empty.
struct ParentsFirst {
  std::vector<int> order, place, cycle;
};
ParentsFirst parents_first(const std::vector<int>& parent);

}  // namespace autorig

// rig_from_joints: a Rig from joints that come from outside the templates (a skinned file's nodes,
// a DCC's armature), given in any order with names, parents and bind transforms. This is the one
// place that puts such joints parents first, makes their names unique (or refuses duplicates), and
// derives their chains from the hierarchy (chains_from_hierarchy); the glTF and FBX readers and the
// Python module's rig_from_joints all call it. It checks what it builds (Skeleton::validate) and
// reports every problem as an Error naming `source` (a file, or "<joints>").
#pragma once

#include <string>
#include <vector>

#include "framework/builder.h"
#include "framework/math.h"

namespace autorig {

struct GivenJoint {
  std::string name;  // empty (with DuplicateNames::rename): "joint<k>", k its place in the input
  int parent = -1;   // index of the parent in the input; -1 for a root
  Vec3 position = Vec3::Zero();         // world-space bind position
  Quat orientation = Quat::Identity();  // world-space bind orientation, unit length
  bool deform = true;                   // false: a control joint (see Joint::deform)
};

enum class DuplicateNames {
  rename,  // a name an earlier joint (in skeleton order) took gets _2, _3 ... (one no joint has)
  refuse,  // a name taken twice is an Error
};

struct RenamedJoint {
  int input = -1;      // the joint's place in the input
  std::string name;    // its name as given ("joint<k>" for an empty one)
  std::string unique;  // the name it got
};

struct JointsAsRig {
  Rig rig;
  std::vector<int> input_of;          // per skeleton joint, its place in the input
  std::vector<int> skeleton_of;       // per input joint, its skeleton index
  std::vector<RenamedJoint> renamed;  // in skeleton order
};

// Joints listed before their parent move to just after it, the given order kept otherwise
// (parents_first). Throws Error(source, "parents", "the parents form a cycle: a -> b -> a") for a
// cycle, Error(source, "joint K ('name')", ...) for a duplicate name it refuses or a position that
// is not finite, and Error(source, ...) with the skeleton's or the chains' own place and message
// when their checks fail.
JointsAsRig rig_from_joints(const std::vector<GivenJoint>& joints, const std::string& rig_name,
                            const std::string& source, DuplicateNames duplicates);

}  // namespace autorig

// Which joints may take a shell. A rig exported from an animation package carries joints that move
// other joints, not the mesh: IK handles and targets, pole vectors, animator controls, locators.
// A strategy that honours Joint::deform (bone_fit) gives them no shell, so before it runs the
// rigid-skin stage (pipeline.h) decides each joint's flag from the rig alone, never from a file's
// weights:
//   - by name: a joint of an imported skeleton whose name holds a control word as a whole token
//     (non_deforming_token below) does not deform, unless a child of it has no such word (it is
//     then a bone the mesh hangs on: the IK-named foot roots of Blender's quadruped rigs);
//   - by a rig's naming of its deforming bones: where two or more joints of an imported skeleton
//     have `DEF` as their first word (Blender Rigify's `DEF-thigh.L`), a joint whose first word
//     is not `DEF` does not deform (Rigify's `ORG-` and `MCH-` bones, its controls and its root);
//   - by place: a joint of an imported skeleton further from the mesh's bounding box than
//     outside_fraction of its diagonal does not deform;
//   - by option: `--deform-joints A,B` (only these deform) and `--no-deform C,D` (these do not).
// Each rule judges one joint by itself, so the children of a joint left out still deform unless
// they too qualify. A template's joints (Joint::module set) keep the builder's flags except where
// an option names them. docs/rigid-skinning.md, "Joints that do not deform", gives the reasons.
#pragma once

#include <string>
#include <vector>

#include "framework/skeleton.h"
#include "skinning/mesh.h"
#include "skinning/spatial_grid.h"

namespace autorig {

struct DeformJointOptions {
  // The name and outside rules. The pipeline turns them off for strategies that give shells to
  // every joint (the seed rules), which must stay exactly as the seed wrote them.
  bool automatic = true;
  double outside_fraction = 0.1;
  std::vector<std::string> only;   // when not empty: these joints deform and no other does
  std::vector<std::string> never;  // these joints do not deform
  // How messages name the two lists: the CLI's options here, the Python keywords there.
  std::string only_option = "--deform-joints";
  std::string never_option = "--no-deform";
};

enum class LeftOutRule { name, outside, only_option, never_option };

struct LeftOutJoint {
  int joint = -1;
  LeftOutRule rule = LeftOutRule::name;
  std::string why;  // "name: IK", "outside the mesh", "--no-deform", "not in --deform-joints"
};

struct DeformJoints {
  std::vector<char> deform;            // per joint: whether it may take a shell
  std::vector<LeftOutJoint> left_out;  // joints this step turned off, in skeleton order
};

// The name split into words: at every character that is not a letter or a digit, between letters
// and digits, before an upper-case letter that follows a lower-case one, and before the last of
// several capitals when a lower-case letter follows ("LegIKTarget_L" -> Leg, IK, Target, L).
std::vector<std::string> name_tokens(const std::string& name);

// The token of `name` (as it is written there) that marks a joint that moves no mesh, or "" when
// none does. Tokens compare without case: "IK", "FK", "pole", "target", "tgt", "ctrl", "ctl",
// "control", "controller", "helper", "locator", "aim", "dummy", "null", "mch" (Blender Rigify's
// mechanism bones), "nub" (3ds Max's end bones) and "footsteps" (3ds Max Biped's ground bone). A
// token that ends with one of the long words ("control", "controller", "ctrl", "target",
// "locator", "helper") counts too, for names written without separators ("LEGCONTROL").
std::string non_deforming_token(const std::string& name);

// The bounding box of the mesh's positions (a box at the origin for a mesh without vertices).
Box mesh_box(const Mesh& mesh);

// Each joint's flag: the skeleton's own, then the rules in the order above. The automatic rules
// are dropped, one by one, where they would leave no joint that deforms. Throws Error (naming the
// option) for a joint name the skeleton lacks, with the closest joint name, for a name in both
// lists, and for options that leave no joint that deforms.
DeformJoints decide_deform_joints(const Skeleton& skeleton, const Box& mesh_box,
                                  const DeformJointOptions& options);

// The skeleton with `decision`'s flags.
Skeleton with_deform_flags(const Skeleton& skeleton, const DeformJoints& decision);

// "left out 3 joints that do not deform: IK_Foot_L (name: IK), pole_knee_R (name: pole), Locator
// (outside the mesh)", or "" when none was.
std::string left_out_summary(const Skeleton& skeleton, const std::vector<LeftOutJoint>& left_out);

// "name", "outside", "only_option" or "never_option": the report's word for each rule.
const char* rule_name(LeftOutRule rule);

}  // namespace autorig

// The rigid-skin stage as one call, and the one mesh reader that takes every input format. The CLI
// (tools/cli) and the bridges (bridges/python, and through it Blender and Maya) call these, so a
// mesh skinned from Python gets the weights the CLI would give it.
#pragma once

#include <string>
#include <vector>

#include "framework/rig.h"
#include "skinning/deform_joints.h"
#include "skinning/gltf_io.h"
#include "skinning/overrides.h"
#include "skinning/rigid.h"
#include "skinning/shells.h"
#include "skinning/smooth_weights.h"
#include "skinning/weights.h"

namespace autorig {

// "out/a.glb" ends with ".glb" (ASCII case-insensitive): how the readers and the CLI pick a format.
bool has_extension(const std::string& path, const std::string& extension);

// A mesh from OBJ, PLY, OFF or STL, or the skinned meshes of a .gltf/.glb/.fbx (their weights
// unused). The skinned readers' warnings (repaired problems) are added to `warnings`.
Mesh read_input_mesh(const std::string& path, std::vector<std::string>& warnings);

// A skinned file by its extension: read_skinned_fbx for .fbx, read_skinned_gltf otherwise.
SkinnedFile read_skinned_file(const std::string& path);

struct RigidSkinOptions {
  std::string strategy;  // empty: default_rigid_strategy()
  double review_threshold = RigidOptions{}.review_threshold;
  BallSide ball_side = RigidOptions{}.ball_side;  // where a ball centred on a joint goes
  DeformJointOptions deform;                      // which joints may take a shell (deform_joints.h)
  SkinMode mode = SkinMode::automatic;
};

struct RigidSkinResult {
  std::string strategy;  // the strategy that ran
  Shells shells;
  std::vector<ShellAssignment> assignments;      // one per shell
  std::vector<std::string> unmatched_overrides;  // one message per override that matched no shell
  DeformJoints deform;  // each joint's flag as the strategy saw it, and the joints left out
  std::vector<ShellTreatment> treatments;  // one per shell
  Weights weights;                         // one list per mesh vertex, in the mesh's order
};

// Which joints deform (decide_deform_joints, for a strategy that honours the flag; a seed rule
// keeps the rig's flags and refuses the deform options), find_shells, the strategy, the overrides
// (when given), then one joint per vertex. Throws Error for an unknown strategy, a deform option
// the strategy cannot follow or naming a joint the skeleton lacks, or an override naming one.
RigidSkinResult rigid_skin(const Mesh& mesh, const Rig& rig, const RigidSkinOptions& options,
                           const OverrideSet* overrides = nullptr);

}  // namespace autorig

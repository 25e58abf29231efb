// Rigid strategies: each shell goes, whole, to one joint. Every strategy takes the same plain
// inputs and returns one assignment per shell; the CLI, the tests and the bridges call the same
// functions (docs/rigid-skinning.md describes each). Strategies:
//   nearest_center - the seed's first idea: the joint closest to the shell's centre;
//   u_direction    - the seed method, exactly (docs/rigid-skinning.md, "The seed strategies");
//   bone_fit       - the default, the project's own: the bone that best explains the shell's
//                    surface, with joint hubs, side joints and chain ends handled, and a
//                    confidence (docs/rigid-skinning.md, "The default: bone_fit").
#pragma once

#include <string>
#include <vector>

#include "framework/chain.h"
#include "framework/skeleton.h"
#include "skinning/mesh.h"
#include "skinning/shells.h"

namespace autorig {

struct ShellAssignment {
  int joint = -1;           // skeleton index
  double confidence = 1.0;  // 0 .. 1
  std::string reason;       // one line a rigger can read
  // The best joints, best first (at least the best two where there are two).
  std::vector<int> candidates;
  // One per candidate: its distance to the shell in model units, lower is closer (bone_fit: the
  // area-weighted mean distance from the shell's surface to the joint's bone; the seed rules: the
  // distance from the point they measure from to the joint).
  std::vector<double> candidate_scores;
  bool flagged = false;     // below the review threshold
  bool overridden = false;  // set by an override
};

struct RigidInput {
  const Mesh& mesh;
  const Shells& shells;
  const Skeleton& skeleton;
  const ChainSet& chains;
};

struct RigidOptions {
  double review_threshold = 0.5;  // shells under this confidence are flagged
};

using RigidStrategy = std::vector<ShellAssignment> (*)(const RigidInput&, const RigidOptions&);

struct RigidStrategyInfo {
  std::string name;
  std::string help;
  RigidStrategy run;
  // Whether it gives no shell to a joint with Joint::deform false (the seed rules use every joint).
  bool honours_deform = false;
};

// The strategies themselves (also reachable through rigid_strategies()).
std::vector<ShellAssignment> rigid_nearest_center(const RigidInput& input,
                                                  const RigidOptions& options);
std::vector<ShellAssignment> rigid_u_direction(const RigidInput& input,
                                               const RigidOptions& options);
std::vector<ShellAssignment> rigid_bone_fit(const RigidInput& input, const RigidOptions& options);

// Every strategy, the default first.
const std::vector<RigidStrategyInfo>& rigid_strategies();
const std::string& default_rigid_strategy();
// Throws Error listing the strategies (with the closest name) when `name` is unknown.
const RigidStrategyInfo& find_rigid_strategy(const std::string& name);

// Per-vertex joints for a set of shell assignments: every vertex of a shell gets its shell's
// joint; a vertex in no shell (used by no face) gets the joint nearest to it, so every input vertex
// is covered.
std::vector<int> joints_per_vertex(const RigidInput& input,
                                   const std::vector<ShellAssignment>& shells);

}  // namespace autorig

// Rigid strategies: each shell goes, whole, to one joint. Every strategy takes the same plain
// inputs and returns one assignment per shell; the CLI, the tests and the bridges call the same
// functions (docs/rigid-skinning.md describes each). Strategies:
//   nearest_center - the seed's first idea: the joint closest to the shell's centre;
//   u_direction    - the seed method, exactly (docs/rigid-skinning.md, "The seed strategies");
//   bone_fit       - rules of the project's own: the bone that best explains the shell's
//                    surface, with joint hubs, side joints and chain ends handled, and a
//                    confidence (docs/rigid-skinning.md, "bone_fit");
//   bone_rank      - a ranking of the nearest bones fitted on the corpus of artist-rigged
//                    characters, with a calibrated confidence (docs/rigid-skinning.md,
//                    "bone_rank");
//   auto           - the default: bone_fit on a rig built from a template, bone_rank on an
//                    imported skeleton.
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
  // The first two candidates move the shell the same (a ball centred on the joint between them):
  // either is right, and the rig's convention (RigidOptions::ball_side) chose.
  bool equivalent = false;
  // The strategy's probability that no one joint moves the shell as the artist would (a piece
  // whose skin bends); -1 where the strategy does not say (bone_rank says).
  double blended = -1;
};

struct RigidInput {
  const Mesh& mesh;
  const Shells& shells;
  const Skeleton& skeleton;
  const ChainSet& chains;
};

// Which side of a joint a ball centred on it goes to, where both move it the same: the parent
// (whose bone ends in it) or the child (whose bone starts in it). The child by default: the
// artists of the shared corpus chose it more often (docs/rigid-skinning.md, "Balls on a joint").
enum class BallSide { parent, child };

struct RigidOptions {
  double review_threshold = 0.5;  // shells under this confidence are flagged
  BallSide ball_side = BallSide::child;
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
std::vector<ShellAssignment> rigid_bone_rank(const RigidInput& input, const RigidOptions& options);
// The default: bone_fit on a skeleton built from a template (every joint has its module),
// bone_rank on any other.
std::vector<ShellAssignment> rigid_auto(const RigidInput& input, const RigidOptions& options);
bool built_from_template(const Skeleton& skeleton);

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

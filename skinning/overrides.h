// Overrides: a rigger's manual fixes ("this shell goes to that joint"), applied after the strategy.
// A fix names its shell by what survives a re-export of the same mesh with renumbered vertices:
// the centre of the shell's welded positions and its welded vertex count (seam splits and vertex
// order do not change either). An override that matches no shell is reported, not dropped silently.
//
//   {"overrides": [{"shell": {"center": [x, y, z], "vertices": 120}, "joint": "arm_L_elbow",
//                   "note": "the elbow guard"},
//                  {"shell": {...}, "treatment": "smooth", "note": "the sleeve bends"}]}
//
// "joint" puts the shell whole on that joint (rigid). "treatment" forces the shell's mode:
// "smooth" (blended weights, smooth_weights.h; no "joint" then) or "rigid" (whole, to "joint" when
// given, else to the strategy's joint).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skinning/rigid.h"

namespace autorig {

struct ShellKey {
  Vec3 center = Vec3::Zero();  // mean of the shell's welded (unique) positions
  std::size_t welded_vertices = 0;
};

enum class ForcedTreatment : signed char { none, rigid, smooth };

struct Override {
  ShellKey shell;
  std::string joint;  // empty: the shell keeps the strategy's joint
  ForcedTreatment treatment = ForcedTreatment::none;
  std::string note;
  std::string pointer;  // where in the file, for messages
};

struct OverrideSet {
  std::string file;
  std::vector<Override> overrides;
};

OverrideSet load_overrides(const std::string& path);
// The same from a parsed document (the Python bridge's dict); `file` names it in messages.
OverrideSet overrides_from_json(const nlohmann::json& document, const std::string& file);
ShellKey shell_key(const Mesh& mesh, const Shells& shells, std::size_t shell);

// Applies the overrides to `assignments`; returns one message per override that matched no shell
// (or named a joint the skeleton lacks: that one throws Error, it is a broken file). `forced`,
// when given, gets one entry per shell: the treatment an override forces (a joint forces rigid).
std::vector<std::string> apply_overrides(const OverrideSet& set, const RigidInput& input,
                                         std::vector<ShellAssignment>& assignments,
                                         std::vector<ForcedTreatment>* forced = nullptr);

}  // namespace autorig

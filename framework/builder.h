// The builder: the one step from the editable side (template, modules, guides) to the computed
// side (a Rig: flat Skeleton + chains). It instantiates modules through the registry, makes mirror
// twins, resolves parents, orders joints parents-first, places them from guides and orients them.
// It validates everything once; on any problem it throws Error and returns nothing half-built.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/rig.h"
#include "framework/rig_template.h"

namespace autorig {

// `warnings`, when given, receives what builds but is probably wrong, one sentence each naming the
// file and place (see docs/templates.md, "Warnings"): a module without a parent beside the root (a
// second root), a left or right module whose joints lie on the other side of X = 0, a module whose
// first joint is farther from its parent joint than kFarFromParent times the rig's size (the
// diagonal of the box around all its joints).
Rig build_rig(const RigTemplate& rig_template, const GuideFile* guides = nullptr,
              std::vector<std::string>* warnings = nullptr);

// A module's first joint farther than this fraction of the rig's size from its parent is a warning.
constexpr double kFarFromParent = 0.25;
// A side's joints whose mean X is on the other side of X = 0 by more than this fraction of the
// rig's size is a warning.
constexpr double kWrongSideTolerance = 0.01;

// Checks a template without placing joints: modules, options, IDs, parents and guide keys.
// Throws like build_rig; guide positions are checked only when `guides` is given or inline.
// Returns the warnings build_rig would give (those about positions only when they are checked).
std::vector<std::string> validate_rig(const RigTemplate& rig_template,
                                      const GuideFile* guides = nullptr);

// A rig from a file: a template (built with the guides at `guides_path` when it is not empty) or a
// skeleton file ("format": "autorig-skeleton"). Throws Error for a broken file, or for guides given
// with a skeleton file. The CLI and the bridges read rigs through this one function.
// A template's warnings go to `warnings` when it is given.
Rig load_rig(const std::string& path, const std::string& guides_path = "",
             std::vector<std::string>* warnings = nullptr);

}  // namespace autorig

// The builder: the one step from the editable side (template, modules, guides) to the computed
// side (a Rig: flat Skeleton + chains). It instantiates modules through the registry, makes mirror
// twins, resolves parents, orders joints parents-first, places them from guides and orients them.
// It validates everything once; on any problem it throws Error and returns nothing half-built.
#pragma once

#include <optional>
#include <string>

#include "framework/rig.h"
#include "framework/rig_template.h"

namespace autorig {

Rig build_rig(const RigTemplate& rig_template, const GuideFile* guides = nullptr);

// Checks a template without placing joints: modules, options, IDs, parents and guide keys.
// Throws like build_rig; guide positions are checked only when `guides` is given or inline.
void validate_rig(const RigTemplate& rig_template, const GuideFile* guides = nullptr);

// A rig from a file: a template (built with the guides at `guides_path` when it is not empty) or a
// skeleton file ("format": "autorig-skeleton"). Throws Error for a broken file, or for guides given
// with a skeleton file. The CLI and the bridges read rigs through this one function.
Rig load_rig(const std::string& path, const std::string& guides_path = "");

}  // namespace autorig

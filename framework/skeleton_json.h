// The skeleton file: every joint parents-first with its ID, parent, module, side, whether it
// deforms, its chain, the previous and next joint in that chain, world position, orientation and
// local transform, then the chains, then the controls and drivers of a template's rig
// (controls_json.h). The same rig always gives byte-identical text.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/rig.h"

namespace autorig {

// `warnings` (a template's, from build_rig) go under "warnings", only when there are some.
nlohmann::ordered_json skeleton_to_json(const Rig& rig,
                                        const std::vector<std::string>& warnings = {});
// The JSON above, indented, with a final newline.
std::string skeleton_to_text(const Rig& rig, const std::vector<std::string>& warnings = {});
// A number, a point and a quaternion as the skeleton file writes them: rounded to 1e-9 so that
// floating-point noise never changes the text, -0 as 0, and of a quaternion's two signs the one
// with w >= 0.
double clean_number(double v);
nlohmann::ordered_json vec_json(const Vec3& v);
nlohmann::ordered_json quat_json(Quat q);

// Reads a skeleton file back (for `autorig skin --rig SKELETON.json`).
Rig rig_from_skeleton_json(const nlohmann::json& json, const std::string& file);

}  // namespace autorig

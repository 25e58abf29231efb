// The skeleton file: every joint parents-first with its ID, parent, module, side, whether it
// deforms, its chain, the previous and next joint in that chain, world position, orientation and
// local transform, then the chains. The same rig always gives byte-identical text.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "framework/rig.h"

namespace autorig {

nlohmann::ordered_json skeleton_to_json(const Rig& rig);
std::string skeleton_to_text(const Rig& rig);  // the JSON above, indented, with a final newline
// Reads a skeleton file back (for `autorig skin --rig SKELETON.json`).
Rig rig_from_skeleton_json(const nlohmann::json& json, const std::string& file);

}  // namespace autorig

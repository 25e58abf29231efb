// The "controls" and "drivers" sections of the skeleton file (controls.h; docs/templates.md,
// "Controls"): written in the rig's order, read back to the same ControlRig, every reference to a
// joint or a control checked, with errors naming the file and the place.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/controls.h"
#include "framework/skeleton.h"

namespace autorig {

nlohmann::ordered_json controls_to_json(const std::vector<Control>& controls);
nlohmann::ordered_json drivers_to_json(const std::vector<Driver>& drivers);
// The controls and drivers of a skeleton file `document` (none where it has no such sections).
ControlRig controls_from_json(const nlohmann::json& document, const std::string& file,
                              const Skeleton& skeleton);

}  // namespace autorig

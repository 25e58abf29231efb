// The JSON Schema of rig templates, generated from the registry's option declarations, so it can
// never disagree with what the loader accepts. `autorig schema` writes it to configs/.
#pragma once

#include <nlohmann/json.hpp>

namespace autorig {

nlohmann::ordered_json rig_template_schema();

}  // namespace autorig

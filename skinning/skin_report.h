// What the rigid-skin stage writes besides a .glb: sparse weights as JSON (per joint, vertex ->
// weight, 0-based input vertex order) and the per-shell report (id, vertex count, centre, joint,
// confidence, reason, candidates), both byte-identical for the same input.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "skinning/rigid.h"
#include "skinning/weights.h"

namespace autorig {

nlohmann::ordered_json weights_to_json(const Skeleton& skeleton, const Weights& weights);
nlohmann::ordered_json shell_report_to_json(const RigidInput& input,
                                            const std::vector<ShellAssignment>& shells,
                                            const std::string& strategy);

}  // namespace autorig

// What the rigid-skin stage writes besides a .glb: sparse weights as JSON (per joint, vertex ->
// weight, 0-based input vertex order) and the per-shell report (id, vertex count, centre, joint,
// confidence, reason, candidates), both byte-identical for the same input; and the summary a
// rigger reads after a run (the CLI prints it, the Python module and the Maya bridge give it).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/rig.h"
#include "skinning/deform_joints.h"
#include "skinning/mesh.h"
#include "skinning/pipeline.h"
#include "skinning/rigid.h"
#include "skinning/shells.h"
#include "skinning/weights.h"

namespace autorig {

nlohmann::ordered_json weights_to_json(const Skeleton& skeleton, const Weights& weights);
// `left_out`: the joints the deform step turned off (RigidSkinResult::deform), listed in the
// report as "left_out_joints".
// `treatments` (RigidSkinResult::treatments, one per shell), when given, adds each shell's
// "treatment" ("rigid" or "smooth") and "treatment_reason", and the summary's "smooth_shells".
nlohmann::ordered_json shell_report_to_json(const RigidInput& input,
                                            const std::vector<ShellAssignment>& shells,
                                            const std::string& strategy,
                                            const std::vector<LeftOutJoint>& left_out = {},
                                            const std::vector<ShellTreatment>& treatments = {});
// [{"joint": "IK_Foot_L", "index": 3, "rule": "name", "why": "name: IK"}, ...]: the report's and
// eval's list of the joints left out.
nlohmann::ordered_json left_out_to_json(const Skeleton& skeleton,
                                        const std::vector<LeftOutJoint>& left_out);

// "shell 17 (64 welded vertices, centre [x, y, z])": how the summary and eval name a shell; the
// centre and welded vertex count are an override's key, so a rigger can copy them into an overrides
// file.
std::string shell_label(const Mesh& mesh, const Shells& shells, std::size_t shell);
// The joint's ID, or "(none)" for an index outside the skeleton (a shell without a joint).
std::string joint_name(const Skeleton& skeleton, int joint);

// The shells the summary lists one by one; it points at the report for the rest.
constexpr std::size_t summary_flagged_listed = 40;

// The summary every skinning command prints: the mesh (as `mesh_name` names it), shells and
// strategy, the joints left out (left_out_summary), how many shells got smooth weights, then the
// flagged shells (id, joint, the best
// two candidates, the reason), the first summary_flagged_listed of them.
std::string skin_summary(const std::string& mesh_name, const Mesh& mesh, const Rig& rig,
                         const RigidSkinResult& result);

}  // namespace autorig

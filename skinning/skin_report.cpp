// The weights JSON and the per-shell report. Both are built in a fixed order from the inputs only
// (no clocks, no hash order), so the same input gives the same bytes; numbers are written in their
// shortest round-trip form. Then the summary a rigger reads.
#include "skinning/skin_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "skinning/overrides.h"

namespace autorig {
namespace {

using nlohmann::ordered_json;

// A float weight as the decimal a person wrote (0.3, not 0.30000001192092896).
double tidy(float value) {
  return std::stod(fmt::format("{}", value));
}

ordered_json number_or_null(double value) {
  return std::isfinite(value) ? ordered_json(value) : ordered_json(nullptr);
}

}  // namespace

ordered_json weights_to_json(const Skeleton& skeleton, const Weights& weights) {
  const std::size_t n = weights.vertex_count();
  std::vector<ordered_json> vertices(skeleton.size(), ordered_json::array());
  std::vector<ordered_json> values(skeleton.size(), ordered_json::array());
  for (std::size_t v = 0; v < n; ++v)
    for (std::uint32_t i = weights.start[v]; i < weights.start[v + 1]; ++i) {
      const Influence& inf = weights.influences[i];
      if (inf.joint < 0 || static_cast<std::size_t>(inf.joint) >= skeleton.size()) continue;
      vertices[inf.joint].push_back(v);
      values[inf.joint].push_back(tidy(inf.weight));
    }
  ordered_json out;
  out["format"] = "autorig-weights";
  out["version"] = 1;
  out["vertex_count"] = n;
  ordered_json joints = ordered_json::array();
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    ordered_json e;
    e["joint"] = skeleton[j].id;
    e["index"] = j;
    e["vertices"] = std::move(vertices[j]);
    e["weights"] = std::move(values[j]);
    joints.push_back(std::move(e));
  }
  out["joints"] = std::move(joints);
  return out;
}

ordered_json left_out_to_json(const Skeleton& skeleton, const std::vector<LeftOutJoint>& left_out) {
  ordered_json out = ordered_json::array();
  for (const LeftOutJoint& l : left_out) {
    ordered_json e;
    e["joint"] = joint_name(skeleton, l.joint);
    e["index"] = l.joint;
    e["rule"] = rule_name(l.rule);
    e["why"] = l.why;
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

ordered_json id_or_null(const Skeleton& skeleton, int j) {
  if (j < 0 || static_cast<std::size_t>(j) >= skeleton.size()) return nullptr;
  return skeleton[j].id;
}

// Shell s's entry in the report's "shells".
ordered_json shell_entry(const RigidInput& input, const ShellAssignment& a, std::size_t s,
                         const ShellKey& key) {
  ordered_json e;
  e["id"] = s;
  e["vertices"] = input.shells.size(s);
  e["welded_vertices"] = key.welded_vertices;
  e["center"] = {key.center.x(), key.center.y(), key.center.z()};
  e["joint"] = id_or_null(input.skeleton, a.joint);
  e["confidence"] = a.confidence;
  e["reason"] = a.reason;
  ordered_json candidates = ordered_json::array();
  for (std::size_t c = 0; c < a.candidates.size(); ++c) {
    ordered_json cj;
    cj["joint"] = id_or_null(input.skeleton, a.candidates[c]);
    cj["distance"] = c < a.candidate_scores.size() ? number_or_null(a.candidate_scores[c])
                                                   : ordered_json(nullptr);
    candidates.push_back(std::move(cj));
  }
  e["candidates"] = std::move(candidates);
  e["flagged"] = a.flagged;
  e["overridden"] = a.overridden;
  e["equivalent"] = a.equivalent;  // the first two candidates move it the same
  return e;
}

// A flagged shell's entry in the report's "flagged": what a rigger needs to decide it.
ordered_json flagged_entry(const Skeleton& skeleton, const ShellAssignment& a, std::size_t s,
                           const ShellKey& key) {
  ordered_json f;
  f["id"] = s;
  f["joint"] = id_or_null(skeleton, a.joint);
  f["candidates"] = ordered_json::array();
  for (std::size_t c = 0; c < a.candidates.size() && c < 2; ++c)
    f["candidates"].push_back(id_or_null(skeleton, a.candidates[c]));
  f["confidence"] = a.confidence;
  f["welded_vertices"] = key.welded_vertices;
  f["center"] = {key.center.x(), key.center.y(), key.center.z()};
  f["reason"] = a.reason;
  return f;
}

}  // namespace

ordered_json shell_report_to_json(const RigidInput& input,
                                  const std::vector<ShellAssignment>& shells,
                                  const std::string& strategy,
                                  const std::vector<LeftOutJoint>& left_out,
                                  const std::vector<ShellTreatment>& treatments) {
  std::size_t flagged = 0, overridden = 0, in_no_shell = 0, smooth = 0;
  for (std::int32_t s : input.shells.shell_of) in_no_shell += s < 0;
  ordered_json list = ordered_json::array(), flagged_list = ordered_json::array();
  for (std::size_t s = 0; s < shells.size() && s < input.shells.count(); ++s) {
    const ShellAssignment& a = shells[s];
    const ShellKey key = shell_key(input.mesh, input.shells, s);
    ordered_json entry = shell_entry(input, a, s, key);
    if (s < treatments.size()) {
      entry["treatment"] = treatments[s].smooth ? "smooth" : "rigid";
      entry["treatment_reason"] = treatments[s].reason;
      smooth += treatments[s].smooth;
    }
    list.push_back(std::move(entry));
    flagged += a.flagged;
    overridden += a.overridden;
    if (a.flagged) flagged_list.push_back(flagged_entry(input.skeleton, a, s, key));
  }
  ordered_json out;
  out["format"] = "autorig-shell-report";
  out["version"] = 1;
  out["mesh"] = input.mesh.file;
  out["strategy"] = strategy;
  ordered_json summary;
  summary["vertices"] = input.mesh.vertex_count();
  summary["vertices_in_no_shell"] = in_no_shell;
  summary["shells"] = input.shells.count();
  summary["flagged"] = flagged;
  summary["overridden"] = overridden;
  summary["joints"] = input.skeleton.size();
  summary["left_out_joints"] = left_out.size();
  if (!treatments.empty()) summary["smooth_shells"] = smooth;
  out["summary"] = std::move(summary);
  out["left_out_joints"] = left_out_to_json(input.skeleton, left_out);
  out["flagged"] = std::move(flagged_list);
  out["shells"] = std::move(list);
  return out;
}

std::string joint_name(const Skeleton& skeleton, int joint) {
  if (joint < 0 || static_cast<std::size_t>(joint) >= skeleton.size()) return "(none)";
  return skeleton[joint].id;
}

std::string shell_label(const Mesh& mesh, const Shells& shells, std::size_t shell) {
  ShellKey key = shell_key(mesh, shells, shell);
  return fmt::format("shell {} ({} welded vertices, centre [{:.6g}, {:.6g}, {:.6g}])", shell,
                     key.welded_vertices, key.center.x(), key.center.y(), key.center.z());
}

std::string skin_summary(const std::string& mesh_name, const Mesh& mesh, const Rig& rig,
                         const RigidSkinResult& result) {
  const Skeleton& skeleton = rig.skeleton;
  std::size_t flagged = 0, overridden = 0;
  for (const ShellAssignment& a : result.assignments) {
    flagged += a.flagged ? 1 : 0;
    overridden += a.overridden ? 1 : 0;
  }
  std::string out =
      fmt::format("skinned {}: {} vertices, {} shells, {} joints{}, strategy {}\n", mesh_name,
                  mesh.vertex_count(), result.shells.count(), skeleton.size(),
                  rig.name.empty() ? "" : " (" + rig.name + ")", result.strategy);
  const std::string left_out = left_out_summary(skeleton, result.deform.left_out);
  if (!left_out.empty()) out += left_out + "\n";
  if (overridden > 0)
    out += fmt::format("{} shell{} set by overrides\n", overridden, overridden == 1 ? "" : "s");
  const std::size_t smooth =
      static_cast<std::size_t>(std::count_if(result.treatments.begin(), result.treatments.end(),
                                             [](const ShellTreatment& t) { return t.smooth; }));
  if (smooth > 0)
    out += fmt::format(
        "{} shell{} smooth (blended over the joints where {} skin bends), {} rigid\n", smooth,
        smooth == 1 ? "" : "s", smooth == 1 ? "its" : "their", result.shells.count() - smooth);
  if (flagged == 0) {
    out += "no shell flagged for review\n";
    return out;
  }
  out += fmt::format("{} shell{} flagged for review:\n", flagged, flagged == 1 ? "" : "s");
  std::size_t listed = 0;
  for (std::size_t s = 0; s < result.assignments.size(); ++s) {
    const ShellAssignment& a = result.assignments[s];
    if (!a.flagged) continue;
    if (listed++ == summary_flagged_listed) {
      out += fmt::format("  ... and {} more (the report lists every shell)\n",
                         flagged - summary_flagged_listed);
      break;
    }
    std::vector<std::string> candidates;
    for (std::size_t c = 0; c < a.candidates.size() && c < 2; ++c)
      candidates.push_back(joint_name(skeleton, a.candidates[c]));
    out += fmt::format(
        "  {}: {} (confidence {:.2f}); candidates {}{}\n", shell_label(mesh, result.shells, s),
        joint_name(skeleton, a.joint), a.confidence,
        candidates.empty() ? std::string("none") : fmt::format("{}", fmt::join(candidates, ", ")),
        a.reason.empty() ? "" : ": " + a.reason);
  }
  return out;
}

}  // namespace autorig

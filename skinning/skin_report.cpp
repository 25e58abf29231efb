// The weights JSON and the per-shell report. Both are built in a fixed order from the inputs only
// (no clocks, no hash order), so the same input gives the same bytes; numbers are written in their
// shortest round-trip form.
#include "skinning/skin_report.h"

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

ordered_json shell_report_to_json(const RigidInput& input,
                                  const std::vector<ShellAssignment>& shells,
                                  const std::string& strategy) {
  const Skeleton& skeleton = input.skeleton;
  auto name = [&](int j) -> ordered_json {
    if (j < 0 || static_cast<std::size_t>(j) >= skeleton.size()) return nullptr;
    return skeleton[j].id;
  };
  std::size_t flagged = 0, overridden = 0, in_no_shell = 0;
  for (std::int32_t s : input.shells.shell_of) in_no_shell += s < 0;
  ordered_json list = ordered_json::array(), flagged_list = ordered_json::array();
  for (std::size_t s = 0; s < shells.size() && s < input.shells.count(); ++s) {
    const ShellAssignment& a = shells[s];
    const ShellKey key = shell_key(input.mesh, input.shells, s);
    ordered_json e;
    e["id"] = s;
    e["vertices"] = input.shells.size(s);
    e["welded_vertices"] = key.welded_vertices;
    e["center"] = {key.center.x(), key.center.y(), key.center.z()};
    e["joint"] = name(a.joint);
    e["confidence"] = a.confidence;
    e["reason"] = a.reason;
    ordered_json candidates = ordered_json::array();
    for (std::size_t c = 0; c < a.candidates.size(); ++c) {
      ordered_json cj;
      cj["joint"] = name(a.candidates[c]);
      cj["distance"] = c < a.candidate_scores.size() ? number_or_null(a.candidate_scores[c])
                                                     : ordered_json(nullptr);
      candidates.push_back(std::move(cj));
    }
    e["candidates"] = std::move(candidates);
    e["flagged"] = a.flagged;
    e["overridden"] = a.overridden;
    flagged += a.flagged;
    overridden += a.overridden;
    if (a.flagged) {
      ordered_json f;
      f["id"] = s;
      f["joint"] = name(a.joint);
      f["candidates"] = ordered_json::array();
      for (std::size_t c = 0; c < a.candidates.size() && c < 2; ++c)
        f["candidates"].push_back(name(a.candidates[c]));
      f["confidence"] = a.confidence;
      f["welded_vertices"] = key.welded_vertices;
      f["center"] = e["center"];
      f["reason"] = a.reason;
      flagged_list.push_back(std::move(f));
    }
    list.push_back(std::move(e));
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
  summary["joints"] = skeleton.size();
  out["summary"] = std::move(summary);
  out["flagged"] = std::move(flagged_list);
  out["shells"] = std::move(list);
  return out;
}

}  // namespace autorig

// Overrides: reading the file, the shell key, and applying the fixes last.
#include "skinning/overrides.h"

#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/closest_word.h"
#include "framework/error.h"
#include "framework/input_limits.h"
#include "framework/json_file.h"

namespace autorig {
namespace {

using nlohmann::json;

std::string key_text(const ShellKey& key) {
  return fmt::format("the shell of {} welded vertices at [{:.6g}, {:.6g}, {:.6g}]",
                     key.welded_vertices, key.center.x(), key.center.y(), key.center.z());
}

void check_keys(const json& object, const std::vector<std::string>& known, const std::string& file,
                const std::string& pointer) {
  for (const auto& [k, value] : object.items()) {
    (void)value;
    bool ok = false;
    for (const std::string& name : known) ok = ok || name == k;
    if (ok) continue;
    std::string message = "unknown key '" + k + "'";
    const std::string near = closest(k, known);
    if (!near.empty()) message += " (did you mean '" + near + "'?)";
    message += "; expected " + fmt::format("{}", fmt::join(known, ", "));
    throw Error(file, pointer, message);
  }
}

Override parse_override(const json& j, const std::string& file, const std::string& pointer) {
  if (!j.is_object())
    throw Error(file, pointer,
                "an override must be an object with \"shell\" and \"joint\" or \"treatment\"");
  check_keys(j, {"shell", "joint", "treatment", "note"}, file, pointer);
  Override o;
  o.pointer = pointer;
  if (!j.contains("shell"))
    throw Error(file, pointer, "missing \"shell\": {\"center\": [x, y, z], \"vertices\": N}");
  if (!j.contains("joint") && !j.contains("treatment"))
    throw Error(file, pointer,
                "missing \"joint\" (the joint the shell goes to, whole) or \"treatment\" "
                "(\"rigid\" or \"smooth\")");
  if (j.contains("treatment")) {
    const json& t = j["treatment"];
    const std::string text = t.is_string() ? t.get<std::string>() : "";
    if (text != "rigid" && text != "smooth")
      throw Error(file, pointer + "/treatment", "expected \"rigid\" or \"smooth\"");
    o.treatment = text == "smooth" ? ForcedTreatment::smooth : ForcedTreatment::rigid;
    if (o.treatment == ForcedTreatment::smooth && j.contains("joint"))
      throw Error(file, pointer + "/joint",
                  "a smooth shell is blended over several joints: give \"joint\" only with "
                  "\"treatment\": \"rigid\" (or none)");
  }
  const json& shell = j["shell"];
  const std::string sp = pointer + "/shell";
  if (!shell.is_object())
    throw Error(file, sp, "expected an object {\"center\": [x, y, z], \"vertices\": N}");
  check_keys(shell, {"center", "vertices"}, file, sp);
  if (!shell.contains("center")) throw Error(file, sp, "missing \"center\": [x, y, z]");
  if (!shell.contains("vertices"))
    throw Error(file, sp, "missing \"vertices\": the shell's welded vertex count");
  const json& c = shell["center"];
  if (!c.is_array() || c.size() != 3)
    throw Error(file, sp + "/center", "expected three numbers [x, y, z]");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!c[i].is_number())
      throw Error(file, sp + "/center/" + std::to_string(i), "expected a number");
    const double v = c[i].get<double>();
    if (!std::isfinite(v))
      throw Error(file, sp + "/center/" + std::to_string(i), "expected a finite number");
    o.shell.center[static_cast<Eigen::Index>(i)] = v;
  }
  const json& n = shell["vertices"];
  if (!n.is_number_integer() || n.get<long long>() <= 0)
    throw Error(file, sp + "/vertices",
                "expected a positive whole number (the shell's welded vertex count)");
  o.shell.welded_vertices = static_cast<std::size_t>(n.get<long long>());
  if (j.contains("joint")) {
    const json& joint = j["joint"];
    if (!joint.is_string() || joint.get<std::string>().empty())
      throw Error(file, pointer + "/joint", "expected the name of a joint");
    o.joint = joint.get<std::string>();
    if (o.joint.size() > max_name_bytes)
      throw Error(file, pointer + "/joint",
                  "the joint name is " + std::to_string(o.joint.size()) +
                      " bytes long; a name is at most " + std::to_string(max_name_bytes));
    o.treatment = ForcedTreatment::rigid;
  }
  if (j.contains("note")) {
    if (!j["note"].is_string()) throw Error(file, pointer + "/note", "expected text");
    o.note = j["note"].get<std::string>();
  }
  return o;
}

double model_size(const Mesh& mesh) {
  if (mesh.positions.empty()) return 0;
  Eigen::Vector3d lo = mesh.positions[0].cast<double>(), hi = lo;
  for (const Vec3f& p : mesh.positions) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return (hi - lo).norm();
}

}  // namespace

OverrideSet load_overrides(const std::string& path) {
  return overrides_from_json(read_json_file(path), path);
}

OverrideSet overrides_from_json(const json& doc, const std::string& path) {
  OverrideSet set;
  set.file = path;
  if (!doc.is_object()) throw Error(path, "", "expected an object {\"overrides\": [...]}");
  check_keys(doc, {"$schema", "description", "overrides"}, path, "");
  if (!doc.contains("overrides"))
    throw Error(path, "", "missing \"overrides\": a list of {\"shell\": ..., \"joint\": ...}");
  const json& list = doc["overrides"];
  if (!list.is_array()) throw Error(path, "/overrides", "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i)
    set.overrides.push_back(parse_override(list[i], path, "/overrides/" + std::to_string(i)));
  return set;
}

ShellKey shell_key(const Mesh& mesh, const Shells& shells, std::size_t shell) {
  ShellKey key;
  std::unordered_set<std::uint32_t> seen;
  seen.reserve(shells.size(shell));
  for (std::uint32_t k = shells.start[shell]; k < shells.start[shell + 1]; ++k) {
    const std::uint32_t v = shells.members[k];
    if (!seen.insert(shells.weld[v]).second) continue;
    key.center += mesh.positions[v].cast<double>();
  }
  key.welded_vertices = seen.size();
  if (!seen.empty()) key.center /= static_cast<double>(seen.size());
  return key;
}

std::vector<std::string> apply_overrides(const OverrideSet& set, const RigidInput& input,
                                         std::vector<ShellAssignment>& assignments,
                                         std::vector<ForcedTreatment>* forced) {
  const Skeleton& skeleton = input.skeleton;
  // Every joint name first: a broken file changes nothing.
  std::vector<int> joint_of(set.overrides.size());
  std::vector<std::string> names;
  for (const Joint& j : skeleton.joints()) names.push_back(j.id);
  for (std::size_t i = 0; i < set.overrides.size(); ++i) {
    const Override& o = set.overrides[i];
    if (o.joint.empty()) {
      joint_of[i] = -1;
      continue;
    }
    const auto j = skeleton.find(o.joint);
    if (!j) {
      std::string message = "the skeleton has no joint '" + o.joint + "'";
      const std::string near = closest(o.joint, names);
      if (!near.empty()) message += " (did you mean '" + near + "'?)";
      throw Error(set.file, o.pointer + "/joint", message);
    }
    joint_of[i] = *j;
  }
  if (assignments.size() != input.shells.count())
    throw Error(set.file, "",
                fmt::format("{} shell assignments for {} shells", assignments.size(),
                            input.shells.count()));

  // Shells by welded vertex count; centres agree within 1e-4 of the model size: a re-export moves
  // vertices by float rounding, and a centre copied from a report or summary has 6 digits.
  std::unordered_map<std::size_t, std::vector<std::pair<std::size_t, Vec3>>> by_count;
  for (std::size_t s = 0; s < input.shells.count(); ++s) {
    const ShellKey key = shell_key(input.mesh, input.shells, s);
    by_count[key.welded_vertices].push_back({s, key.center});
  }
  const double tolerance = std::max(1e-4 * model_size(input.mesh), 1e-12);
  if (forced) forced->assign(input.shells.count(), ForcedTreatment::none);
  std::vector<std::string> unmatched;
  for (std::size_t i = 0; i < set.overrides.size(); ++i) {
    const Override& o = set.overrides[i];
    bool matched = false;
    auto it = by_count.find(o.shell.welded_vertices);
    if (it != by_count.end())
      for (const auto& [s, centre] : it->second) {
        if ((centre - o.shell.center).norm() > tolerance) continue;
        matched = true;
        if (forced) (*forced)[s] = o.treatment;
        if (joint_of[i] < 0) continue;  // a treatment alone: the strategy's joint stands
        ShellAssignment& a = assignments[s];
        a.joint = joint_of[i];
        a.confidence = 1.0;
        a.flagged = false;
        a.overridden = true;
        a.reason =
            "override (" + set.file + " " + o.pointer + ")" + (o.note.empty() ? "" : ": " + o.note);
      }
    if (!matched)
      unmatched.push_back(fmt::format(
          "{}: at {}: the override of {} ({}) matches no shell", set.file, o.pointer,
          key_text(o.shell),
          !o.joint.empty() ? "to " + o.joint
                           : (o.treatment == ForcedTreatment::smooth ? "smooth" : "rigid")));
  }
  return unmatched;
}

}  // namespace autorig

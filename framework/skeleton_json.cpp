#include "framework/skeleton_json.h"

#include <cmath>

#include <fmt/format.h>

#include "framework/controls_json.h"
#include "framework/error.h"
#include "framework/json_file.h"

namespace autorig {

using nlohmann::json;
using nlohmann::ordered_json;

double clean_number(double v) {
  double r = std::round(v * 1e9) / 1e9;
  return r == 0.0 ? 0.0 : r;
}

ordered_json vec_json(const Vec3& v) {
  return ordered_json::array({clean_number(v.x()), clean_number(v.y()), clean_number(v.z())});
}

ordered_json quat_json(Quat q) {
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one of the two equal quaternions, always the same one
  return ordered_json::array(
      {clean_number(q.x()), clean_number(q.y()), clean_number(q.z()), clean_number(q.w())});
}

namespace {

ordered_json id_or_null(const Skeleton& s, int index) {
  if (index < 0) return nullptr;
  return s[index].id;
}

}  // namespace

ordered_json skeleton_to_json(const Rig& rig, const std::vector<std::string>& warnings) {
  const Skeleton& s = rig.skeleton;
  ordered_json out;
  out["format"] = "autorig-skeleton";
  out["version"] = 1;
  out["name"] = rig.name;
  out["axes"] = {{"aim", AxisConvention::axis_text(rig.axes.aim, rig.axes.aim_negative)},
                 {"up", AxisConvention::axis_text(rig.axes.up, rig.axes.up_negative)}};
  ordered_json joints = ordered_json::array();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Joint& j = s[i];
    int index = static_cast<int>(i);
    Transform local = s.local(index);
    ordered_json o;
    o["id"] = j.id;
    o["parent"] = id_or_null(s, j.parent);
    o["module"] = j.module;
    o["side"] = j.side;
    o["deform"] = j.deform;
    o["chain"] = rig.chains.chains()[rig.chains.chain_of(index)].name;
    o["previous"] = s[rig.chains.previous(index)].id;
    o["next"] = s[rig.chains.next(index)].id;
    o["position"] = vec_json(j.position);
    o["orientation"] = quat_json(j.orientation);
    o["local"] = {{"translation", vec_json(local.translation)},
                  {"rotation", quat_json(local.rotation)}};
    joints.push_back(std::move(o));
  }
  out["joints"] = std::move(joints);
  ordered_json chains = ordered_json::array();
  for (const Chain& c : rig.chains.chains()) {
    ordered_json o;
    o["name"] = c.name;
    o["module"] = c.module;
    o["attach"] = id_or_null(s, c.attach);
    ordered_json ids = ordered_json::array();
    for (int j : c.joints) ids.push_back(s[j].id);
    o["joints"] = std::move(ids);
    chains.push_back(std::move(o));
  }
  out["chains"] = std::move(chains);
  // Only when there are some: an imported skeleton has no controls.
  if (!rig.controls.controls.empty()) out["controls"] = controls_to_json(rig.controls.controls);
  if (!rig.controls.drivers.empty()) out["drivers"] = drivers_to_json(rig.controls.drivers);
  // Only when there are some, so a clean template's file is as it always was.
  if (!warnings.empty()) out["warnings"] = warnings;
  return out;
}

std::string skeleton_to_text(const Rig& rig, const std::vector<std::string>& warnings) {
  return json_file_text(skeleton_to_json(rig, warnings));
}

Rig rig_from_skeleton_json(const json& j, const std::string& file) {
  auto fail = [&](const std::string& at, const std::string& what) { throw Error(file, at, what); };
  if (!j.is_object() || j.value("format", "") != "autorig-skeleton")
    fail("/format", "expected an autorig skeleton file (\"format\": \"autorig-skeleton\")");
  if (!j.contains("joints") || !j["joints"].is_array())
    fail("/joints", "expected a list of joints");
  Rig rig;
  rig.name = j.value("name", "");
  auto point = [&](const json& v, const std::string& at, std::size_t n) {
    if (!v.is_array() || v.size() != n) fail(at, fmt::format("expected {} numbers", n));
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        fail(at, fmt::format("expected {} finite numbers", n));
      out.push_back(v[i].get<double>());
    }
    return out;
  };
  if (j.contains("axes") && j["axes"].is_object()) {
    AxisConvention::parse_axis(j["axes"].value("aim", "x"), rig.axes.aim, rig.axes.aim_negative);
    AxisConvention::parse_axis(j["axes"].value("up", "y"), rig.axes.up, rig.axes.up_negative);
  }
  const json& joints = j["joints"];
  for (std::size_t i = 0; i < joints.size(); ++i) {
    std::string at = "/joints/" + std::to_string(i);
    const json& o = joints[i];
    if (!o.is_object() || !o.contains("id") || !o["id"].is_string())
      fail(at, "expected a joint with a string \"id\"");
    Joint joint;
    joint.id = o["id"].get<std::string>();
    if (o.contains("parent") && !o["parent"].is_null()) {
      if (!o["parent"].is_string()) fail(at + "/parent", "expected a joint ID or null");
      auto parent = rig.skeleton.find(o["parent"].get<std::string>());
      if (!parent)
        fail(at + "/parent",
             "the parent '" + o["parent"].get<std::string>() + "' is not listed before this joint");
      joint.parent = *parent;
    }
    joint.module = o.value("module", "");
    joint.side = o.value("side", "");
    if (o.contains("deform")) {
      if (!o["deform"].is_boolean()) fail(at + "/deform", "expected true or false");
      joint.deform = o["deform"].get<bool>();
    }
    auto p = point(o.value("position", json()), at + "/position", 3);
    joint.position = Vec3(p[0], p[1], p[2]);
    auto q = point(o.value("orientation", json::array({0, 0, 0, 1})), at + "/orientation", 4);
    joint.orientation = Quat(q[3], q[0], q[1], q[2]);
    if (joint.orientation.norm() < 1e-9)
      fail(at + "/orientation", "expected a non-zero quaternion");
    joint.orientation.normalize();
    try {
      rig.skeleton.add(std::move(joint));
    } catch (const Error& e) {
      fail(at, e.message());
    }
  }
  std::vector<Chain> chains;
  if (j.contains("chains") && j["chains"].is_array()) {
    for (std::size_t c = 0; c < j["chains"].size(); ++c) {
      const json& o = j["chains"][c];
      std::string at = "/chains/" + std::to_string(c);
      Chain chain;
      chain.name = o.value("name", "");
      chain.module = o.value("module", "");
      if (o.contains("attach") && o["attach"].is_string()) {
        auto a = rig.skeleton.find(o["attach"].get<std::string>());
        if (!a) fail(at + "/attach", "unknown joint '" + o["attach"].get<std::string>() + "'");
        chain.attach = *a;
      }
      if (!o.contains("joints") || !o["joints"].is_array())
        fail(at + "/joints", "expected a list of joint IDs");
      for (const json& id : o["joints"]) {
        if (!id.is_string()) fail(at + "/joints", "expected joint IDs");
        auto k = rig.skeleton.find(id.get<std::string>());
        if (!k) fail(at + "/joints", "unknown joint '" + id.get<std::string>() + "'");
        chain.joints.push_back(*k);
      }
      chains.push_back(std::move(chain));
    }
  } else {
    chains = chains_from_hierarchy(rig.skeleton);
  }
  try {
    rig.chains = ChainSet(rig.skeleton, std::move(chains));
  } catch (const Error& e) {
    fail("/chains", e.message());
  }
  mark_chain_end_markers(rig.skeleton, rig.chains);
  rig.controls = controls_from_json(j, file, rig.skeleton);
  return rig;
}

}  // namespace autorig

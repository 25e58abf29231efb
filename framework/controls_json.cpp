#include "framework/controls_json.h"

#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "framework/error.h"
#include "framework/skeleton_json.h"

namespace autorig {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

ordered_json space_json(const SpaceRef& s) {
  if (!s.control.empty()) return {{"control", s.control}};
  if (!s.joint.empty()) return {{"joint", s.joint}};
  return nullptr;
}

ordered_json constraint_json(const Constraint& x) {
  ordered_json o;
  o["kind"] = constraint_kind_name(x.kind);
  o["joints"] = x.joints;
  if (x.kind == ConstraintKind::ik) {
    o["tip"] = x.tip;
    o["pole"] = x.pole.empty() ? ordered_json(nullptr) : ordered_json(x.pole);
  }
  if (!x.target.empty()) o["target"] = space_json(x.target);
  if (x.weight)
    o["weight"] = {
        {"control", x.weight->control}, {"attribute", x.weight->attribute}, {"on", x.weight->on}};
  return o;
}

}  // namespace

ordered_json controls_to_json(const std::vector<Control>& controls) {
  ordered_json out = ordered_json::array();
  for (const Control& c : controls) {
    ordered_json o;
    o["name"] = c.name;
    o["kind"] = control_kind_name(c.kind);
    o["module"] = c.module;
    o["side"] = c.side;
    o["shape"] = control_shape_name(c.shape);
    o["colour"] = {clean_number(c.colour[0]), clean_number(c.colour[1]), clean_number(c.colour[2])};
    o["size"] = clean_number(c.size);
    o["position"] = vec_json(c.position);
    o["orientation"] = quat_json(c.orientation);
    o["joint"] = c.joint.empty() ? ordered_json(nullptr) : ordered_json(c.joint);
    o["parent"] = space_json(c.parent);
    ordered_json constraints = ordered_json::array();
    for (const Constraint& x : c.constraints) constraints.push_back(constraint_json(x));
    o["constraints"] = std::move(constraints);
    ordered_json attributes = ordered_json::array();
    for (const ControlAttribute& a : c.attributes)
      attributes.push_back({{"name", a.name},
                            {"value", clean_number(a.value)},
                            {"min", clean_number(a.minimum)},
                            {"max", clean_number(a.maximum)},
                            {"help", a.help}});
    o["attributes"] = std::move(attributes);
    out.push_back(std::move(o));
  }
  return out;
}

ordered_json drivers_to_json(const std::vector<Driver>& drivers) {
  ordered_json out = ordered_json::array();
  for (const Driver& d : drivers)
    out.push_back({{"kind", driver_kind_name(d.kind)},
                   {"joint", d.joint},
                   {"source", d.source},
                   {"weight", clean_number(d.weight)}});
  return out;
}

namespace {

// Reads one section with errors that name the file and the JSON pointer.
class Reader {
 public:
  Reader(const std::string& file, const Skeleton& skeleton) : file_(file), skeleton_(skeleton) {}

  [[noreturn]] void fail(const std::string& at, const std::string& what) const {
    throw Error(file_, at, what);
  }

  const json& member(const json& o, const std::string& key, const std::string& at) const {
    if (!o.contains(key)) fail(at, "expected a member \"" + key + "\"");
    return o[key];
  }

  std::string text(const json& o, const std::string& key, const std::string& at,
                   bool optional = false) const {
    if (optional && (!o.contains(key) || o[key].is_null())) return "";
    const json& v = member(o, key, at);
    if (!v.is_string()) fail(at + "/" + key, "expected a string");
    return v.get<std::string>();
  }

  double number(const json& o, const std::string& key, const std::string& at) const {
    const json& v = member(o, key, at);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(at + "/" + key, "expected a finite number");
    return v.get<double>();
  }

  std::vector<double> numbers(const json& o, const std::string& key, const std::string& at,
                              std::size_t n) const {
    const json& v = member(o, key, at);
    if (!v.is_array() || v.size() != n) fail(at + "/" + key, fmt::format("expected {} numbers", n));
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(at + "/" + key, fmt::format("expected {} finite numbers", n));
      out.push_back(x.get<double>());
    }
    return out;
  }

  std::string joint(const json& o, const std::string& key, const std::string& at,
                    bool optional) const {
    std::string id = text(o, key, at, optional);
    if (!id.empty() && !skeleton_.find(id)) fail(at + "/" + key, "unknown joint '" + id + "'");
    return id;
  }

  SpaceRef space(const json& o, const std::string& key, const std::string& at) const {
    if (!o.contains(key) || o[key].is_null()) return {};
    const json& v = o[key];
    const std::string here = at + "/" + key;
    if (!v.is_object() || v.size() != 1 || !(v.contains("control") || v.contains("joint")))
      fail(here, "expected null, {\"control\": NAME} or {\"joint\": ID}");
    SpaceRef s;
    if (v.contains("control"))
      s.control = text(v, "control", here);
    else
      s.joint = joint(v, "joint", here, false);
    return s;
  }

  template <class E>
  E kind(const json& o, const std::string& at, std::optional<E> (*from)(std::string_view),
         const char* choices) const {
    const std::string name = text(o, "kind", at);
    std::optional<E> k = from(name);
    if (!k) fail(at + "/kind", fmt::format("unknown kind '{}'; expected one of {}", name, choices));
    return *k;
  }

  Constraint constraint(const json& o, const std::string& at) const {
    if (!o.is_object()) fail(at, "expected a constraint object");
    Constraint x;
    x.kind = kind<ConstraintKind>(o, at, constraint_kind_from, "fk, ik, orient");
    const json& joints = member(o, "joints", at);
    if (!joints.is_array()) fail(at + "/joints", "expected a list of joint IDs");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (!joints[i].is_string() || !skeleton_.find(joints[i].get<std::string>()))
        fail(fmt::format("{}/joints/{}", at, i), "expected the ID of a joint of the rig");
      x.joints.push_back(joints[i].get<std::string>());
    }
    if (x.kind == ConstraintKind::ik) {
      x.tip = joint(o, "tip", at, false);
      x.pole = text(o, "pole", at, true);
    }
    x.target = space(o, "target", at);
    if (o.contains("weight") && !o["weight"].is_null()) {
      const json& w = o["weight"];
      const std::string here = at + "/weight";
      if (!w.is_object()) fail(here, "expected {\"control\", \"attribute\", \"on\"}");
      const double on = number(w, "on", here);
      if (on != 0 && on != 1) fail(here + "/on", "expected 0 or 1");
      x.weight = Switch{text(w, "control", here), text(w, "attribute", here), static_cast<int>(on)};
    }
    if (x.joints.empty() && x.target.empty())
      fail(at, "expected joints to drive, or a target for the control to follow");
    return x;
  }

  Control control(const json& o, const std::string& at) const {
    if (!o.is_object()) fail(at, "expected a control object");
    Control c;
    c.name = text(o, "name", at);
    if (c.name.empty()) fail(at + "/name", "expected a non-empty name");
    c.kind = kind<ControlKind>(o, at, control_kind_from,
                               "world, root, cog, fk, ik, pole, settings, head");
    c.module = text(o, "module", at, true);
    c.side = text(o, "side", at, true);
    const std::string shape = text(o, "shape", at);
    std::optional<ControlShape> s = control_shape_from(shape);
    if (!s)
      fail(at + "/shape",
           "unknown shape '" + shape +
               "'; expected one of circle, square, box, sphere, diamond, arrows, gear");
    c.shape = *s;
    const std::vector<double> rgb = numbers(o, "colour", at, 3);
    for (std::size_t i = 0; i < 3; ++i) c.colour[i] = rgb[i];
    c.size = number(o, "size", at);
    if (!(c.size > 0)) fail(at + "/size", "expected a size above 0");
    const std::vector<double> p = numbers(o, "position", at, 3);
    c.position = Vec3(p[0], p[1], p[2]);
    const std::vector<double> q = numbers(o, "orientation", at, 4);
    c.orientation = Quat(q[3], q[0], q[1], q[2]);
    if (c.orientation.norm() < 1e-9) fail(at + "/orientation", "expected a non-zero quaternion");
    c.orientation.normalize();
    c.joint = joint(o, "joint", at, true);
    c.parent = space(o, "parent", at);
    const json& constraints = member(o, "constraints", at);
    if (!constraints.is_array()) fail(at + "/constraints", "expected a list");
    for (std::size_t i = 0; i < constraints.size(); ++i)
      c.constraints.push_back(constraint(constraints[i], fmt::format("{}/constraints/{}", at, i)));
    const json& attributes = member(o, "attributes", at);
    if (!attributes.is_array()) fail(at + "/attributes", "expected a list");
    for (std::size_t i = 0; i < attributes.size(); ++i) {
      const std::string here = fmt::format("{}/attributes/{}", at, i);
      const json& a = attributes[i];
      if (!a.is_object()) fail(here, "expected an attribute object");
      ControlAttribute attr{text(a, "name", here), number(a, "value", here), number(a, "min", here),
                            number(a, "max", here), text(a, "help", here, true)};
      if (!(attr.minimum <= attr.value && attr.value <= attr.maximum))
        fail(here, "expected min <= value <= max");
      c.attributes.push_back(std::move(attr));
    }
    return c;
  }

  // Every control a control names is in the rig, and every switch names an attribute it has.
  void check_references(const ControlRig& rig) const {
    std::unordered_map<std::string, const Control*> by_name;
    for (std::size_t k = 0; k < rig.controls.size(); ++k)
      if (!by_name.emplace(rig.controls[k].name, &rig.controls[k]).second)
        fail(fmt::format("/controls/{}/name", k),
             "a second control named '" + rig.controls[k].name + "'");
    for (std::size_t k = 0; k < rig.controls.size(); ++k) {
      const Control& c = rig.controls[k];
      const std::string at = fmt::format("/controls/{}", k);
      auto known = [&](const std::string& name, const std::string& where) {
        if (!name.empty() && !by_name.count(name)) fail(where, "unknown control '" + name + "'");
      };
      known(c.parent.control, at + "/parent");
      for (std::size_t i = 0; i < c.constraints.size(); ++i) {
        const Constraint& x = c.constraints[i];
        const std::string here = fmt::format("{}/constraints/{}", at, i);
        known(x.pole, here + "/pole");
        known(x.target.control, here + "/target");
        if (!x.weight) continue;
        known(x.weight->control, here + "/weight");
        const Control* owner = by_name.at(x.weight->control);
        bool has = false;
        for (const ControlAttribute& a : owner->attributes)
          has = has || a.name == x.weight->attribute;
        if (!has)
          fail(here + "/weight", fmt::format("control '{}' has no attribute '{}'",
                                             x.weight->control, x.weight->attribute));
      }
    }
  }

 private:
  const std::string& file_;
  const Skeleton& skeleton_;
};

}  // namespace

ControlRig controls_from_json(const json& document, const std::string& file,
                              const Skeleton& skeleton) {
  const Reader r(file, skeleton);
  ControlRig rig;
  if (document.contains("controls")) {
    const json& controls = document["controls"];
    if (!controls.is_array()) r.fail("/controls", "expected a list of controls");
    for (std::size_t k = 0; k < controls.size(); ++k)
      rig.controls.push_back(r.control(controls[k], fmt::format("/controls/{}", k)));
  }
  if (document.contains("drivers")) {
    const json& drivers = document["drivers"];
    if (!drivers.is_array()) r.fail("/drivers", "expected a list of drivers");
    for (std::size_t k = 0; k < drivers.size(); ++k) {
      const std::string at = fmt::format("/drivers/{}", k);
      const json& o = drivers[k];
      if (!o.is_object()) r.fail(at, "expected a driver object");
      rig.drivers.push_back({r.kind<DriverKind>(o, at, driver_kind_from, "twist, orient"),
                             r.joint(o, "joint", at, false), r.joint(o, "source", at, false),
                             r.number(o, "weight", at)});
    }
  }
  r.check_references(rig);
  return rig;
}

}  // namespace autorig

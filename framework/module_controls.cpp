// The controls every module has by default (FK per joint) and the pieces modules build theirs
// from: one control, an FK chain, an IK chain with its pole and switch.
#include <algorithm>
#include <cmath>

#include "framework/module.h"

namespace autorig {
namespace {

// The FK control this module made for `joint`. A module's controls are the last ones added, so
// the search walks back from the end and stops at another module's.
Control* fk_control_of(ControlRig& rig, const std::string& module, const std::string& joint) {
  for (auto it = rig.controls.rbegin(); it != rig.controls.rend() && it->module == module; ++it)
    if (it->joint == joint && !it->constraints.empty() &&
        it->constraints.front().kind == ConstraintKind::fk)
      return &*it;
  return nullptr;
}

Vec3 position_of(const ControlContext& context, const std::string& joint) {
  return context.skeleton[static_cast<std::size_t>(context.skeleton.index(joint))].position;
}

// The length of the bones `bones` and the tip they end at, joint to joint.
double chain_length(const ControlContext& context, const std::vector<std::string>& bones,
                    const std::string& tip) {
  double length = 0;
  for (std::size_t i = 0; i < bones.size(); ++i)
    length += (position_of(context, i + 1 < bones.size() ? bones[i + 1] : tip) -
               position_of(context, bones[i]))
                  .norm();
  return length;
}

}  // namespace

std::vector<OptionSpec> ModuleBase::control_options() {
  return {boolean_option("fk", true, "an FK control on each joint the animator turns"),
          number_option("control_scale", 1.0, "the size of this module's control shapes, times",
                        0.001, 1000)};
}

std::string ModuleBase::control_name(const std::string& label) const {
  return id(label) + "_ctrl";
}

double ModuleBase::bone_length(const ControlContext& context, const ChainDef& chain,
                               std::size_t position) {
  const Vec3 at = position_of(context, chain.ids[position]);
  if (position + 1 < chain.ids.size())
    return (position_of(context, chain.ids[position + 1]) - at).norm();
  if (position > 0) return (at - position_of(context, chain.ids[position - 1])).norm();
  const int j = context.skeleton.index(chain.ids[position]);
  const int parent = context.skeleton[static_cast<std::size_t>(j)].parent;
  if (parent >= 0) return (at - context.skeleton[static_cast<std::size_t>(parent)].position).norm();
  return 0;
}

Control ModuleBase::make_control(const ControlContext& context, ControlKind kind,
                                 const std::string& name, const std::string& joint,
                                 ControlShape shape, double length) const {
  Control c;
  c.name = name;
  c.kind = kind;
  c.module = instance_name();
  c.side = side_name(side());
  c.joint = joint;
  if (!joint.empty()) {
    const Joint& j = context.skeleton[static_cast<std::size_t>(context.skeleton.index(joint))];
    c.side = j.side;
    c.position = j.position;
    c.orientation = j.orientation;
  }
  c.shape = shape;
  c.colour = control_colour(c.side, kind);
  // Half the bone, kept between 2% and 25% of the rig so that no shape vanishes or swallows it.
  c.size = options().number("control_scale") *
           std::clamp(0.5 * length, 0.02 * context.rig_size, 0.25 * context.rig_size);
  return c;
}

void ModuleBase::add_fk_chain(const ControlContext& context, const ChainDef& chain,
                              ControlRig& out) const {
  for (std::size_t k = 0; k < chain.ids.size(); ++k) {
    const std::string& id = chain.ids[k];
    const int j = context.skeleton.index(id);
    const Joint& joint = context.skeleton[static_cast<std::size_t>(j)];
    if (joint.chain_end_marker || !joint.deform) continue;
    Control c = make_control(context, ControlKind::fk, id + "_fk_ctrl", id, ControlShape::circle,
                             bone_length(context, chain, k));
    if (joint.parent >= 0) {
      const std::string& parent = context.skeleton[static_cast<std::size_t>(joint.parent)].id;
      if (const Control* p = fk_control_of(out, c.module, parent))
        c.parent.control = p->name;
      else
        c.parent.joint = parent;
    }
    c.constraints.push_back({ConstraintKind::fk, {id}, "", "", {}, std::nullopt});
    out.controls.push_back(std::move(c));
  }
}

void ModuleBase::add_controls(const ControlContext& context, ControlRig& out) const {
  if (!options().boolean("fk")) return;
  for (const ChainDef& chain : context.chains) add_fk_chain(context, chain, out);
}

namespace {

// Where a pole goes: out from the joint the chain bends at (`bend`: an elbow, a knee), away from
// the line from the chain's first joint to its tip, `distance` times the chain's `length` away. A
// straight chain bends toward that joint's up axis (the axis convention's up, which orient_chain
// points along the bend).
Vec3 pole_position(const ControlContext& context, const std::string& first, const std::string& tip,
                   const std::string& bend, double length, double distance) {
  const Vec3 a = position_of(context, first), line = position_of(context, tip) - a;
  const Vec3 mid = position_of(context, bend);
  const double t = line.squaredNorm() > 0 ? (mid - a).dot(line) / line.squaredNorm() : 0;
  Vec3 out = mid - (a + t * line);
  if (out.norm() < 1e-6 * std::max(length, 1e-12)) {
    const Quat& q =
        context.skeleton[static_cast<std::size_t>(context.skeleton.index(bend))].orientation;
    Vec3 up = Vec3::Zero();
    up[context.axes.up] = context.axes.up_negative ? -1 : 1;
    out = q * up;
  }
  return mid + out.normalized() * distance * length;
}

}  // namespace

void ModuleBase::add_ik(const ControlContext& context, const std::string& key,
                        const std::vector<std::string>& bones, const std::string& tip,
                        const std::string& pole_joint, double ik_default, ControlRig& out) const {
  const double length = chain_length(context, bones, tip);
  const std::string module = instance_name();
  std::vector<Control*> fk;
  for (const std::string& b : bones) fk.push_back(fk_control_of(out, module, b));
  const bool switched = std::all_of(fk.begin(), fk.end(), [](Control* c) { return c; });
  // The tip takes the IK control's rotation unless it only marks where the last bone ends.
  const bool tip_turns =
      !context.skeleton[static_cast<std::size_t>(context.skeleton.index(tip))].chain_end_marker;
  if (Control* c = fk_control_of(out, module, tip)) fk.push_back(c);
  std::optional<Switch> ik_on, fk_on;
  if (switched) {
    Control settings = make_control(context, ControlKind::settings, control_name(key + "settings"),
                                    tip, ControlShape::gear, 0.25 * length);
    settings.parent.joint = tip;
    settings.joint.clear();
    settings.attributes.push_back(
        {"ik_fk", ik_default, 0, 1, "0: the FK controls move the chain; 1: the IK control"});
    ik_on = Switch{settings.name, "ik_fk", 1};
    fk_on = Switch{settings.name, "ik_fk", 0};
    for (Control* c : fk) c->constraints.front().weight = fk_on;
    out.controls.push_back(std::move(settings));
  }
  Control ik = make_control(context, ControlKind::ik, control_name(key + "ik"), tip,
                            ControlShape::box, 0.3 * length);
  ik.joint.clear();
  ik.parent.joint = context.top_joint;
  std::string pole;
  if (!pole_joint.empty()) {
    Control p = make_control(context, ControlKind::pole, control_name(key + "pole"), "",
                             ControlShape::diamond, 0.1 * length);
    p.position = pole_position(context, bones.front(), tip, pole_joint, length,
                               options().number("pole_distance"));
    p.parent.joint = context.top_joint;
    pole = p.name;
    out.controls.push_back(std::move(p));
  }
  ik.constraints.push_back({ConstraintKind::ik, bones, tip, pole, {}, ik_on});
  if (tip_turns) ik.constraints.push_back({ConstraintKind::orient, {tip}, "", "", {}, ik_on});
  out.controls.push_back(std::move(ik));
}

void ModuleBasic::add_controls(const ControlContext& context, ControlRig& out) const {
  ModuleBase::add_controls(context, out);
  if (!options().boolean("ik")) return;
  for (const ChainDef& chain : context.chains) {
    // The bones are every joint but the last; the last (the chain's end) is the tip.
    if (chain.ids.size() < 3) continue;
    std::vector<std::string> bones(chain.ids.begin(), chain.ids.end() - 1);
    const std::string key = chain.key.empty() ? "" : chain.key + "_";
    add_ik(context, key, bones, chain.ids.back(), "", 1.0, out);
  }
}

}  // namespace autorig

// Controls: what an animator grabs, described for any DCC to build (after mGear's components and
// Rigify's rig types, which each make the deform joints and the controls that move them). The
// deform skeleton stays as it is; a ControlRig lies beside it and names joints by ID:
// - a Control is a shape the animator moves: its kind, shape, colour, rest transform, the control
//   or joint it hangs from (its parent space), the joints it drives and its attributes (an IK/FK
//   switch, a head's follow);
// - a Constraint says how one control moves joints (or another control): FK copies the control's
//   transform onto a joint, IK solves a chain to the control with a pole, orient takes only the
//   rotation; a switch weights it by an attribute;
// - a Driver moves a joint from other joints with no control of its own (twist and corrective
//   joints: driven, not animated).
// Modules contribute them (ModuleBase::add_controls); the builder gathers them into Rig::controls
// and the skeleton file carries them (skeleton_json.h). docs/templates.md, "Controls", describes
// every field.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/math.h"

namespace autorig {

enum class ControlKind { world, root, cog, fk, ik, pole, settings, head };
enum class ControlShape { circle, square, box, sphere, diamond, arrows, gear };
enum class ConstraintKind { fk, ik, orient };
enum class DriverKind { twist, orient };

std::string_view control_kind_name(ControlKind kind);
std::string_view control_shape_name(ControlShape shape);
std::string_view constraint_kind_name(ConstraintKind kind);
std::string_view driver_kind_name(DriverKind kind);
// The inverses; nothing for an unknown name.
std::optional<ControlKind> control_kind_from(std::string_view name);
std::optional<ControlShape> control_shape_from(std::string_view name);
std::optional<ConstraintKind> constraint_kind_from(std::string_view name);
std::optional<DriverKind> driver_kind_from(std::string_view name);

// A number the animator sets on a control (an IK/FK blend, a head's follow).
struct ControlAttribute {
  std::string name;
  double value = 0, minimum = 0, maximum = 1;
  std::string help;
  bool operator==(const ControlAttribute&) const = default;
};

// What a constraint or a control hangs from: a control by name, or a joint by ID (a finger's first
// control hangs from the wrist joint, whichever of IK or FK moves it). Both empty: the world.
struct SpaceRef {
  std::string control, joint;
  bool empty() const { return control.empty() && joint.empty(); }
  bool operator==(const SpaceRef&) const = default;
};

// An attribute that weights a constraint: the weight is the attribute's value where `on` is 1,
// one minus it where `on` is 0 (FK is on at 0 of an "ik_fk" switch, IK at 1).
struct Switch {
  std::string control, attribute;
  int on = 1;
  bool operator==(const Switch&) const = default;
};

struct Constraint {
  ConstraintKind kind = ConstraintKind::fk;
  // fk: the joints (one) that take the control's whole transform.
  // ik: the bones of the chain, first to last (a bone runs from its joint to the next), and the
  //     tip, the joint after the last bone, which the solver brings to the control.
  // orient: the joints that take the control's rotation; or, with no joints, the control itself
  //     takes the rotation of `target` (a head that keeps its world orientation).
  std::vector<std::string> joints;
  std::string tip;               // ik only
  std::string pole;              // ik: the pole control; empty: no pole
  SpaceRef target;               // orient on the control itself only
  std::optional<Switch> weight;  // none: always fully on
  bool operator==(const Constraint&) const = default;
};

struct Control {
  std::string name;  // "arm_L_wrist_ik_ctrl"; unique in the rig
  ControlKind kind = ControlKind::fk;
  std::string module;  // the module instance that made it ("arm_L")
  std::string side;    // "left", "right" or "center"
  ControlShape shape = ControlShape::circle;
  std::array<double, 3> colour{};  // RGB 0..1, by side and kind
  double size = 1;                 // the shape's radius in model units
  Vec3 position = Vec3::Zero();    // rest transform, world space
  Quat orientation = Quat::Identity();
  std::string joint;  // the joint it sits on (an FK control's joint), or empty
  SpaceRef parent;    // its parent space
  std::vector<Constraint> constraints;
  std::vector<ControlAttribute> attributes;
};

// A joint moved by other joints, with no control: it takes `weight` of the source's turn (a twist
// joint a share of the roll about the bone's axis; a corrective joint a share of its rotation).
struct Driver {
  DriverKind kind = DriverKind::twist;
  std::string joint, source;
  double weight = 1;
  bool operator==(const Driver&) const = default;
};

struct ControlRig {
  std::vector<Control> controls;
  std::vector<Driver> drivers;
  bool empty() const { return controls.empty() && drivers.empty(); }
  const Control* find(const std::string& name) const;
};

// The colour of a control of `side` ("left", "right", "center") and kind: blue on the left, red on
// the right, yellow in the centre; IK, pole and settings controls lighter than FK ones.
std::array<double, 3> control_colour(const std::string& side, ControlKind kind);

}  // namespace autorig

// Modules: the editable parts of a rig (after Rigify's rig types and mGear's components).
//   ModuleBase  - identity (type, name, side, parent), options, naming, placement from guides;
//                 modules whose joints are their own, with no `length` (root, head, hand, the
//                 limbs), derive from it directly;
//   ModuleBasic - adds one idea: a chain of `length` joints and an end (finger, spine, tail ...);
//                 a claw is two such chains of one length on a base joint.
// A module only describes joints: their IDs in chain order, how they hang together, and where the
// guides put them. The framework's builder turns all modules into one Skeleton and its chains.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/controls.h"
#include "framework/guides.h"
#include "framework/math.h"
#include "framework/naming.h"
#include "framework/options.h"
#include "framework/orientation.h"
#include "framework/skeleton.h"

namespace autorig {

// A parent named by module and joint label, independent of the naming pattern: the object form
// {"module": "spine", "joint": "chest", "side": "left"} (joint and side optional). The string form
// "spine.chest" is kept in ModuleSpec::parent and read the same way when it is not a joint ID.
struct ParentRef {
  std::string module;        // empty: the parent is ModuleSpec::parent
  std::string joint;         // a joint label of that module; empty: its first joint
  std::optional<Side> side;  // which side's module, where the name is on both sides
};

// One module instance as the template states it, already checked for form.
struct ModuleSpec {
  std::string type;
  std::string name;
  Side side = Side::center;
  std::string parent;    // ID of the joint it attaches to, or "module.label"; empty for a root
  ParentRef parent_ref;  // the object form of the parent
  bool mirror = false;
  // A module written once with "count": N is N copies named NAME1 ... NAMEN; each copy keeps the
  // written name here and its number (1-based), for guides given as a list.
  std::string group;
  int copy = 0;
  int copy_count = 0;
  std::optional<AxisConvention> axes;  // the module's own "orientation"; none: the template's
  Options options;
  nlohmann::json guides;       // the template's "guides" object (or null)
  std::string guides_pointer;  // where `guides` was written; empty: pointer + "/guides"
  std::string file;            // where it was written, for errors
  std::string pointer;         // JSON pointer of the module in that file
};

// One chain a module makes. Its first joint hangs from `attach` (a joint of this module, or empty
// for the module's parent); each further joint hangs from the one before it.
struct ChainDef {
  std::string key;  // guide key of the chain: "" for the module's main chain
  std::vector<std::string>
      labels;                    // index labels in chain order ("1", "2", "end" / "shoulder" ...)
  std::vector<std::string> ids;  // the joint IDs, from the template's naming
  std::string attach;            // joint ID it hangs from; empty: the module's parent
  // Three of the chain's joint IDs whose triangle is the plane the chain bends in (shoulder,
  // elbow, wrist for an arm). Empty: the plane of all the chain's bends together.
  std::vector<std::string> plane;
  // The chain's side where it differs from the module's (a head's eyes); it decides the joints'
  // side and whether they are oriented as a right-side mirror image.
  std::optional<Side> side;
};

// What a module's controls see of the built rig (ModuleBase::add_controls).
struct ControlContext {
  const Skeleton& skeleton;      // the whole rig, placed and oriented
  std::vector<ChainDef> chains;  // this module's chains, as chains() gave them
  std::string top_joint;         // the root of the rig's tree this module hangs in
  double rig_size = 1;           // the diagonal of the box around all joints (1 if it is empty)
  AxisConvention axes;           // the axes the joints are oriented by
};

class ModuleBase {
 public:
  ModuleBase(ModuleSpec spec, const Naming& naming);
  virtual ~ModuleBase() = default;
  ModuleBase(const ModuleBase&) = delete;
  ModuleBase& operator=(const ModuleBase&) = delete;

  const ModuleSpec& spec() const { return spec_; }
  const std::string& type() const { return spec_.type; }
  const std::string& name() const { return spec_.name; }
  Side side() const { return spec_.side; }
  const Options& options() const { return spec_.options; }
  const Naming& naming() const { return naming_; }
  // "arm_L": the module's name with its side label, as it is shown in the skeleton file.
  std::string instance_name() const;

  // The chains of the module, parents before children.
  virtual std::vector<ChainDef> chains() const = 0;
  // Guide keys besides the chains' own: single points or lines the module reads ("eye", "cog").
  virtual std::vector<std::string> extra_guide_keys() const { return {}; }
  // World positions of every joint of chains(), by ID. The default spreads each chain along the
  // guide line of its key; modules with derived joints (twists, correctives) override it.
  virtual std::map<std::string, Vec3> place(const ModuleGuides& guides) const;
  // Whether the joint of this label moves the mesh; false for control joints (a placement root).
  virtual bool deforms(const std::string& label) const {
    (void)label;
    return true;
  }
  // The controls and drivers this module contributes. The default is an FK control per joint of
  // every chain (not the end markers, not control joints), each in its parent joint's control's
  // space, when the option "fk" is on (it is by default).
  virtual void add_controls(const ControlContext& context, ControlRig& out) const;

  // The control options every module type takes ("fk", "control_scale"); the registry adds them
  // to each type's own declaration, so they are declared once.
  static std::vector<OptionSpec> control_options();

 protected:
  // A joint ID of this module: the naming pattern filled with (name, side, label).
  std::string id(const std::string& label) const;
  std::string id(const std::string& name, Side side, const std::string& label) const;
  // Labels "1" ... "n" and the end label.
  std::vector<std::string> numbered_labels(int n) const;
  // A chain of labelled joints named after this module (or after `name`, for sub-chains).
  ChainDef make_chain(const std::string& key, const std::vector<std::string>& labels,
                      const std::string& attach = "", const std::string& name = "") const;
  // The default placement of one chain, used by place().
  static void place_chain(const ModuleGuides& guides, const ChainDef& chain,
                          std::map<std::string, Vec3>& out);

  // A guide that can place a single joint no guide line spreads (a claw's base, a twist joint, an
  // eye): the point of a key, or the first or last point of a key's line ("" = the main line).
  struct GuideSource {
    enum class Kind { point, line_start, line_end };
    Kind kind;
    std::string key;
    static GuideSource point(std::string key) { return {Kind::point, std::move(key)}; }
    static GuideSource line_start(std::string key) { return {Kind::line_start, std::move(key)}; }
    static GuideSource line_end(std::string key) { return {Kind::line_end, std::move(key)}; }
  };
  // Where such a joint goes: its own per-joint guide, else the first of `sources` the guides give;
  // nothing when none of them is given (the module then derives it, or reports it missing).
  static std::optional<Vec3> guided_position(const ModuleGuides& guides,
                                             const std::string& joint_id,
                                             const std::vector<GuideSource>& sources);

  // Control helpers (module_controls.cpp).
  // A control named `name` of this module: kind, shape, colour by the joint's side, size from
  // `length` (model units) times the option "control_scale", on `joint` (its rest transform) or at
  // the origin when `joint` is empty.
  Control make_control(const ControlContext& context, ControlKind kind, const std::string& name,
                       const std::string& joint, ControlShape shape, double length) const;
  // The name of a control of this module: the naming pattern with `label`, then "_ctrl".
  std::string control_name(const std::string& label) const;
  // FK controls along `chain` (skipping end markers and joints that do not deform), each driving
  // its joint, each in the space of the control of its parent joint if this module made one, else
  // of the parent joint itself.
  void add_fk_chain(const ControlContext& context, const ChainDef& chain, ControlRig& out) const;
  // IK over the bones `bones` to `tip`: an IK control on the tip (in the rig's top joint's space),
  // a pole control where `pole_joint` names the joint the chain bends at (the option
  // "pole_distance", which a type with a pole declares, chain lengths out from it, away from the
  // line from the first joint to the tip, so that joint lies in the plane of the first joint, the
  // tip and the pole), and, where FK controls already drive these joints, a settings control with
  // an "ik_fk" switch (0 FK, 1 IK; `ik_default` at rest) that weights both.
  void add_ik(const ControlContext& context, const std::string& key,
              const std::vector<std::string>& bones, const std::string& tip,
              const std::string& pole_joint, double ik_default, ControlRig& out) const;
  // The length of a joint's bone: to the next joint of its chain, else from the one before.
  static double bone_length(const ControlContext& context, const ChainDef& chain,
                            std::size_t position);

 private:
  ModuleSpec spec_;
  Naming naming_;
};

// A chain of variable length: `length` joints numbered from 1, and an end joint; or, with the
// option `joint_names`, joints labelled by those names (coxa, femur, tibia, tarsus) and an end.
class ModuleBasic : public ModuleBase {
 public:
  // Checks the joint names: distinct labels of letters, digits and underscores, not the end label.
  ModuleBasic(ModuleSpec spec, const Naming& naming);

  // The declaration every basic chain shares, with the module type's own default length
  // (required when `default_length` is null).
  static std::vector<OptionSpec> basic_options(const nlohmann::json& default_length,
                                               const std::string& what);

  // FK on every chain, and with the option "ik" an IK control at the tip of every chain of two
  // bones or more (a tail, a spine, a claw's finger).
  void add_controls(const ControlContext& context, ControlRig& out) const override;

  // The number of joints before the end joint: the count of joint names, else `length`.
  int length() const;
  std::vector<ChainDef> chains() const override;

 protected:
  // The chain's labels: the joint names (or "1" ... "length"), then the end label.
  std::vector<std::string> chain_labels() const;

 private:
  std::vector<std::string> joint_names() const;
};

}  // namespace autorig

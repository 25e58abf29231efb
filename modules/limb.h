// ModuleLimb: a chain of named joints (clavicle, shoulder, elbow ...) that can add twist joints.
// Each twist joint is a one-joint chain hanging from the first joint of its segment, placed at
// k/(n+1) of the way along the segment (upper arm, forearm, thigh, shin), so a limb twists along
// its length without breaking the main chain. Shared by human_arm, human_leg and quadruped_leg.
// Its joints are named, not counted, so it is a ModuleBase and has no `length`.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "framework/module.h"

namespace autorig {

class ModuleLimb : public ModuleBase {
 public:
  using ModuleBase::ModuleBase;

  // The declaration of the twist option, for a limb type that has one.
  static OptionSpec twist_option(const std::string& segments);
  // The IK options every limb type takes ("ik", "pole_distance").
  static std::vector<OptionSpec> ik_options();
  // The options of a limb type: its own, then the IK options.
  static std::vector<OptionSpec> with_ik_options(std::vector<OptionSpec> own);

  // FK along the main chain; IK from the bend plane's first joint to ik_tip() with a pole in that
  // plane and an IK/FK switch; the twist joints driven by the end of their segment.
  void add_controls(const ControlContext& context, ControlRig& out) const override;

  // The main chain (bending in the plane of bend_plane()), then the twist chains.
  std::vector<ChainDef> chains() const override;
  // The main chain from its guides; twist joints derived from it unless placed per joint.
  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override;

 protected:
  // A stretch of the main chain that twist joints spread along.
  struct TwistSegment {
    std::string name;  // "upperarm": twist labels are "upperarm_twist_1" ...
    std::string from;  // label of the joint the twists hang from
    std::string to;    // label of the joint the segment ends at
  };

  // Labels of the main chain, first to last; the last one acts as the end joint.
  virtual std::vector<std::string> main_labels() const = 0;
  virtual std::vector<TwistSegment> twist_segments() const { return {}; }
  // Three main-chain labels whose triangle is the plane the limb bends in (so the elbow or knee
  // bends in it); empty: the plane of all the chain's bends.
  virtual std::vector<std::string> bend_plane() const { return {}; }
  // The main-chain label the IK control sits on: the bend plane's last joint by default (a
  // wrist, an ankle); a quadruped's leg reaches its paw, three bones from the hip.
  virtual std::string ik_tip() const { return bend_plane().empty() ? "" : bend_plane().back(); }
  // The switch's value at rest: 1, IK (legs stand on the ground); an arm starts in FK.
  virtual double ik_default() const { return 1.0; }
  // Twist joints per segment: the "twist_joints" option, 0 for a type without it.
  int twist_count() const;

  // The labels of one segment's twist joints.
  std::vector<std::string> twist_labels(const TwistSegment& segment) const;
  // Where a derived one-joint chain of `label` goes: its per-joint guide, else a point (or the
  // start of a line) under its label, else `derived`.
  Vec3 guided_or(const ModuleGuides& guides, const std::string& label, const Vec3& derived) const;
};

}  // namespace autorig

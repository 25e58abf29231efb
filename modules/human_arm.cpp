// human_arm: clavicle, shoulder, elbow, wrist and an end joint. Corrective shoulder joints
// (one-joint chains on the clavicle, pushed out from the shoulder) keep the deltoid's volume when
// the arm is raised; twist joints spread the forearm's and the upper arm's roll along their length.
#include <cmath>

#include "framework/registry.h"
#include "modules/limb.h"

namespace autorig {
namespace {

// How far the corrective joints sit from the shoulder, as a fraction of the upper arm's length.
constexpr double kCorrectiveOffset = 0.2;

// `world` with its component along the unit `axis` removed, normalised; `fallback` if that leaves
// nothing (the limb points along `world`).
Vec3 perpendicular(const Vec3& world, const Vec3& axis, const Vec3& fallback) {
  Vec3 v = world - world.dot(axis) * axis;
  return v.norm() > 1e-9 ? Vec3(v.normalized()) : fallback;
}

class HumanArm : public ModuleLimb {
 public:
  using ModuleLimb::ModuleLimb;

  std::vector<ChainDef> chains() const override {
    std::vector<ChainDef> out = ModuleLimb::chains();
    for (const std::string& label : corrective_labels())
      out.push_back(make_chain(label, {label}, id("clavicle")));
    return out;
  }

  // The limb's controls; the corrective joints take half the shoulder's turn.
  void add_controls(const ControlContext& context, ControlRig& out) const override {
    ModuleLimb::add_controls(context, out);
    for (const std::string& label : corrective_labels())
      out.drivers.push_back({DriverKind::orient, id(label), id("shoulder"), 0.5});
  }

  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override {
    std::map<std::string, Vec3> out = ModuleLimb::place(guides);
    if (!options().boolean("corrective_shoulder")) return out;
    const Vec3 shoulder = out.at(id("shoulder"));
    const Vec3 upper_arm = out.at(id("elbow")) - shoulder;
    const double reach = kCorrectiveOffset * upper_arm.norm();
    const Vec3 aim = upper_arm.norm() > 1e-9 ? Vec3(upper_arm.normalized()) : Vec3::UnitX();
    // World forward (+Z) and up (+Y) made perpendicular to the upper arm: the same on both sides,
    // so a mirrored twin gets mirror-image correctives.
    const Vec3 forward = perpendicular(Vec3::UnitZ(), aim, Vec3::UnitZ());
    const Vec3 up = perpendicular(Vec3::UnitY(), aim, Vec3::UnitY());
    const Vec3 offsets[] = {reach * forward, -reach * forward, reach * up};
    std::vector<std::string> labels = corrective_labels();
    for (std::size_t i = 0; i < labels.size(); ++i)
      out[id(labels[i])] = guided_or(guides, labels[i], shoulder + offsets[i]);
    return out;
  }

 protected:
  std::vector<std::string> main_labels() const override {
    return {"clavicle", "shoulder", "elbow", "wrist", naming().end_label};
  }
  std::vector<TwistSegment> twist_segments() const override {
    return {{"upperarm", "shoulder", "elbow"}, {"forearm", "elbow", "wrist"}};
  }
  std::vector<std::string> bend_plane() const override { return {"shoulder", "elbow", "wrist"}; }
  double ik_default() const override { return 0.0; }

 private:
  std::vector<std::string> corrective_labels() const {
    if (!options().boolean("corrective_shoulder")) return {};
    return {"shoulder_fwd", "shoulder_back", "shoulder_up"};
  }
};

std::vector<OptionSpec> human_arm_options() {
  return ModuleLimb::with_ik_options(
      {boolean_option("corrective_shoulder", false,
                      "add shoulder_fwd, shoulder_back and shoulder_up joints on the clavicle to "
                      "keep the shoulder's volume"),
       ModuleLimb::twist_option("upper arm and forearm")});
}

}  // namespace

AUTORIG_REGISTER_MODULE(
    HumanArm, "human_arm",
    "a human arm: clavicle, shoulder, elbow, wrist and end, with optional corrective "
    "and twist joints",
    human_arm_options());

}  // namespace autorig

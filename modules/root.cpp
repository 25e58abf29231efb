// root: the rig's top joint on the ground (root_C) and the centre of gravity above it (root_C_cog),
// which the spine and legs hang from. The root sits at the origin unless a guide moves it.
#include "framework/registry.h"

namespace autorig {
namespace {

class Root : public ModuleBase {
 public:
  using ModuleBase::ModuleBase;

  std::vector<ChainDef> chains() const override { return {make_chain("", {"", "cog"})}; }
  std::vector<std::string> extra_guide_keys() const override { return {"cog"}; }
  // root_C places the whole rig on the ground; the body hangs from the cog.
  bool deforms(const std::string& label) const override { return label != ""; }

  // world (the rig's place, never keyed by a walk cycle), root under it and the cog under the
  // root, which the body hangs from.
  void add_controls(const ControlContext& context, ControlRig& out) const override {
    const std::string root = id(""), cog = id("cog");
    Control world = make_control(context, ControlKind::world, control_name("world"), root,
                                 ControlShape::arrows, 0.5 * context.rig_size);
    world.joint.clear();
    out.controls.push_back(world);
    if (!options().boolean("fk")) return;
    Control r = make_control(context, ControlKind::root, control_name(""), root,
                             ControlShape::circle, 0.4 * context.rig_size);
    r.parent.control = world.name;
    r.constraints.push_back({ConstraintKind::fk, {root}, "", "", {}, std::nullopt});
    Control c = make_control(context, ControlKind::cog, control_name("cog"), cog,
                             ControlShape::square, 0.24 * context.rig_size);
    c.parent.control = r.name;
    c.constraints.push_back({ConstraintKind::fk, {cog}, "", "", {}, std::nullopt});
    out.controls.push_back(std::move(r));
    out.controls.push_back(std::move(c));
  }

  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override {
    // The main line runs from the root to the cog.
    const std::string root = id(""), cog = id("cog");
    std::optional<Vec3> cog_at =
        guided_position(guides, cog, {GuideSource::point("cog"), GuideSource::line_end("")});
    if (!cog_at)
      guides.nothing_places(cog,
                            "a guide point \"cog\": [x, y, z], \"start\" and \"end\" (root, cog),");
    return {
        {root, guided_position(guides, root, {GuideSource::line_start("")}).value_or(Vec3::Zero())},
        {cog, *cog_at}};
  }
};

}  // namespace

AUTORIG_REGISTER_MODULE(
    Root, "root",
    "the rig's root on the ground and the centre of gravity (cog) the body hangs from", {});

}  // namespace autorig

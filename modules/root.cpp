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

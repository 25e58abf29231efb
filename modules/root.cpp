// root: the rig's top joint on the ground (root_C) and the centre of gravity above it (root_C_cog),
// which the spine and legs hang from. The root sits at the origin unless a guide moves it.
#include <fmt/format.h>

#include "framework/error.h"
#include "framework/registry.h"

namespace autorig {
namespace {

class Root : public ModuleBasic {
 public:
  using ModuleBasic::ModuleBasic;

  std::vector<ChainDef> chains() const override { return {make_chain("", {"", "cog"})}; }
  std::vector<std::string> extra_guide_keys() const override { return {"cog"}; }
  // root_C places the whole rig on the ground; the body hangs from the cog.
  bool deforms(const std::string& label) const override { return label != ""; }

  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override {
    const std::string root = id(""), cog = id("cog");
    const GuideLine* line = guides.line("");
    std::map<std::string, Vec3> out;
    if (auto p = guides.joint(root)) {
      out[root] = *p;
    } else {
      out[root] = line ? line->points.front() : Vec3::Zero();
    }
    if (auto p = guides.joint(cog)) {
      out[cog] = *p;
    } else if (auto q = guides.point("cog")) {
      out[cog] = *q;
    } else if (line) {
      out[cog] = line->points.back();
    } else {
      throw Error(
          guides.file, guides.pointer,
          fmt::format(
              "nothing places joint '{}': expected a guide point \"cog\": [x, y, z], \"start\" "
              "and \"end\" (root, cog), or a position for the joint under \"joints\"",
              cog));
    }
    return out;
  }
};

}  // namespace

AUTORIG_REGISTER_MODULE(
    Root, "root",
    "the rig's root on the ground and the centre of gravity (cog) the body hangs from", {});

}  // namespace autorig

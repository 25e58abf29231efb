// claw: a crustacean's pincer on the module's parent (a wrist): a base joint and two opposed
// fingers hanging from it, claw_L_upper_1 ... claw_L_upper_end and claw_L_lower_1 ...
// claw_L_lower_end. Guides: the point "base" and the lines "upper" and "lower".
#include "framework/registry.h"

namespace autorig {
namespace {

class Claw : public ModuleBasic {
 public:
  using ModuleBasic::ModuleBasic;

  std::vector<ChainDef> chains() const override {
    return {make_chain("", {"base"}), finger("upper"), finger("lower")};
  }
  std::vector<std::string> extra_guide_keys() const override { return {"base"}; }

  std::map<std::string, Vec3> place(const ModuleGuides& guides) const override {
    const std::string base = id("base");
    std::optional<Vec3> at =
        guided_position(guides, base, {GuideSource::point("base"), GuideSource::line_start("")});
    if (!at) guides.nothing_places(base, "a guide point \"base\": [x, y, z]");
    std::map<std::string, Vec3> out = {{base, *at}};
    place_chain(guides, finger("upper"), out);
    place_chain(guides, finger("lower"), out);
    return out;
  }

 private:
  // One finger of the pincer: labels "upper_1" ... "upper_end", hanging from the base.
  ChainDef finger(const std::string& part) const {
    std::vector<std::string> labels;
    for (const std::string& label : chain_labels()) labels.push_back(part + "_" + label);
    return make_chain(part, labels, id("base"));
  }
};

}  // namespace

AUTORIG_REGISTER_MODULE(
    Claw, "claw",
    "a crustacean's pincer on a wrist: a base joint and two opposed fingers, upper and lower",
    ModuleBasic::basic_options(2, "pincer finger"));

}  // namespace autorig

// claw: a crustacean's pincer on the module's parent (a wrist): a base joint and two opposed
// fingers hanging from it, claw_L_upper_1 ... claw_L_upper_end and claw_L_lower_1 ...
// claw_L_lower_end. Guides: the point "base" and the lines "upper" and "lower".
#include <fmt/format.h>

#include "framework/error.h"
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
    std::map<std::string, Vec3> out;
    if (auto p = guides.joint(base)) {
      out[base] = *p;
    } else if (auto q = guides.point("base")) {
      out[base] = *q;
    } else if (const GuideLine* line = guides.line("")) {
      out[base] = line->points.front();
    } else {
      throw Error(
          guides.file, guides.pointer,
          fmt::format("nothing places joint '{}': expected a guide point \"base\": [x, y, z] or a "
                      "position for the joint under \"joints\"",
                      base));
    }
    place_chain(guides, finger("upper"), out);
    place_chain(guides, finger("lower"), out);
    return out;
  }

 private:
  // One finger of the pincer: labels "upper_1" ... "upper_end", hanging from the base.
  ChainDef finger(const std::string& part) const {
    std::vector<std::string> labels;
    for (const std::string& label : numbered_labels(length())) labels.push_back(part + "_" + label);
    return make_chain(part, labels, id("base"));
  }
};

}  // namespace

AUTORIG_REGISTER_MODULE(
    Claw, "claw",
    "a crustacean's pincer on a wrist: a base joint and two opposed fingers, upper and lower",
    ModuleBasic::basic_options(2, "pincer finger"));

}  // namespace autorig

// human_leg: hip, knee, ankle, ball and toe (the toe ends the chain), with optional twist joints
// along the thigh and the shin.
#include "framework/registry.h"
#include "modules/limb.h"

namespace autorig {
namespace {

class HumanLeg : public ModuleLimb {
 public:
  using ModuleLimb::ModuleLimb;

 protected:
  std::vector<std::string> main_labels() const override {
    return {"hip", "knee", "ankle", "ball", "toe"};
  }
  std::vector<std::string> bend_plane() const override { return {"hip", "knee", "ankle"}; }
  std::vector<TwistSegment> twist_segments() const override {
    return {{"thigh", "hip", "knee"}, {"shin", "knee", "ankle"}};
  }
};

}  // namespace

AUTORIG_REGISTER_MODULE(HumanLeg, "human_leg",
                        "a human leg: hip, knee, ankle, ball and toe, with optional twist joints",
                        ModuleLimb::with_ik_options({ModuleLimb::twist_option("thigh and shin")}));

}  // namespace autorig

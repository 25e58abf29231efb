// quadruped_leg: a four-legged animal's leg standing on its toes (dog, cat, horse). A hind leg is
// hip, knee, hock, paw, toe; a front leg has a moving shoulder blade: scapula, shoulder, elbow,
// wrist, paw, toe. The toe ends the chain.
#include "framework/registry.h"
#include "modules/limb.h"

namespace autorig {
namespace {

class QuadrupedLeg : public ModuleLimb {
 public:
  using ModuleLimb::ModuleLimb;

 protected:
  std::vector<std::string> main_labels() const override {
    if (options().boolean("front")) return {"scapula", "shoulder", "elbow", "wrist", "paw", "toe"};
    return {"hip", "knee", "hock", "paw", "toe"};
  }
  std::vector<std::string> bend_plane() const override {
    if (options().boolean("front")) return {"shoulder", "elbow", "wrist"};
    return {"hip", "knee", "hock"};
  }
  // Three bones to the paw (mGear's leg_3jnt): hip, knee and hock, or shoulder, elbow and wrist.
  std::string ik_tip() const override { return "paw"; }
};

}  // namespace

AUTORIG_REGISTER_MODULE(
    QuadrupedLeg, "quadruped_leg",
    "a four-legged animal's leg: hip, knee, hock, paw, toe (hind) or scapula, shoulder, "
    "elbow, wrist, paw, toe (front)",
    ModuleLimb::with_ik_options({boolean_option(
        "front", false,
        "a front leg (scapula, shoulder, elbow, wrist, paw, toe) instead of a hind leg")}));

}  // namespace autorig

// basic_finger: one finger (or toe) from the knuckle to the tip, e.g. finger_L_1 ... finger_L_3,
// finger_L_end.
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(
    ModuleBasic, "basic_finger",
    "a finger or toe: a chain from the knuckle to the tip, with an end joint at the tip",
    ModuleBasic::basic_options(3, "finger"));

}  // namespace autorig

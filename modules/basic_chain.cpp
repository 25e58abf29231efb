// basic_chain: a plain chain of any length, for parts that have no module of their own (an antenna,
// a strap, a quadruped's ear, a spider's leg). Its length has no default: the rigger says how long
// it is, or names its joints with joint_names (coxa, femur, tibia, tarsus).
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(
    ModuleBasic, "basic_chain",
    "a chain of any length with an end joint, for parts without a module of their own",
    ModuleBasic::basic_options(nullptr, ""));

}  // namespace autorig

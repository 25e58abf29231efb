// basic_spine: a spine from the pelvis to the chest; arms and the neck hang from its last joint.
#include "framework/module.h"
#include "framework/registry.h"

namespace autorig {

AUTORIG_REGISTER_MODULE(
    ModuleBasic, "basic_spine",
    "a spine from the pelvis to the chest, with an end joint at the base of the neck",
    ModuleBasic::basic_options(5, "spine"));

}  // namespace autorig
